// An off-screen OpenGL context rendered by Mesa's llvmpipe into a buffer in main memory.
//
// This class is the only place that knows OSMesa: an EGL (surfaceless) backend can replace it
// with the same interface (OSMesa was removed upstream in Mesa 25.1, docs/dependencies.md).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

namespace turnlab::render {

/// RAII owner of an OSMesa context (OpenGL 3.3+ core profile) and its RGBA8 colour buffer.
/// Not thread-safe; one context is current per thread.
class OsmesaContext {
 public:
  using ProcAddress = void (*)();

  /// Creates a core-profile context (3.3 requested, Mesa answers 4.5) with a `width` x `height`
  /// RGBA8 default framebuffer whose row 0 is the top of the image (OSMESA_Y_UP = 0), and makes
  /// it current. Throws std::invalid_argument for a non-positive size and std::runtime_error
  /// when OSMesa cannot create or bind the context (the message says which call failed).
  OsmesaContext(int width, int height);
  ~OsmesaContext();
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  /// Makes this context current on the calling thread. Throws std::runtime_error on failure.
  void MakeCurrent();

  /// Waits until all GL commands have finished, so that pixels() holds the last frame.
  void Finish();

  /// The default framebuffer: width() * height() RGBA8 pixels, row 0 at the top, valid after
  /// Finish().
  const std::uint8_t* pixels() const { return buffer_.get(); }
  int width() const { return width_; }
  int height() const { return height_; }

  /// "4.5 (Core Profile) Mesa 22.3.6 / llvmpipe (...)": the GL version and renderer strings.
  const std::string& description() const { return description_; }

  /// The address of a GL function for this kind of context, or null when unknown.
  static ProcAddress GetProcAddress(const char* name);

 private:
  struct Handle;
  int width_;
  int height_;
  std::unique_ptr<std::uint8_t[]> buffer_;
  std::unique_ptr<Handle> handle_;
  std::string description_;
};

}  // namespace turnlab::render
