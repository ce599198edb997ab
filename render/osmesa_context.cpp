#include "render/osmesa_context.h"

#include <GL/osmesa.h>
#include <dlfcn.h>

#include <mutex>
#include <stdexcept>
#include <string>

namespace turnlab::render {

struct OsmesaContext::Handle {
  OSMesaContext context = nullptr;
};

namespace {

using GetStringFn = const GLubyte* (*)(GLenum);
using FinishFn = void (*)();

// libOSMesa, loaded on first use: linking it would load it and LLVM (about 0.1 s) at the start of
// every turnlab command, rendering or not (docs/dependencies.md, "OSMesa").
struct OsmesaLibrary {
  decltype(&::OSMesaCreateContextAttribs) create_context_attribs = nullptr;
  decltype(&::OSMesaDestroyContext) destroy_context = nullptr;
  decltype(&::OSMesaMakeCurrent) make_current = nullptr;
  decltype(&::OSMesaPixelStore) pixel_store = nullptr;
  decltype(&::OSMesaGetProcAddress) get_proc_address = nullptr;
};

template <class F>
void Resolve(void* library, const char* name, F& f) {
  f = reinterpret_cast<F>(dlsym(library, name));
  if (f == nullptr) throw std::runtime_error(std::string("libOSMesa has no ") + name);
}

// The loaded library; throws std::runtime_error naming the library when it cannot be loaded.
// Loaded once per process and never unloaded (LLVM does not support being unloaded).
const OsmesaLibrary& Osmesa() {
  static OsmesaLibrary lib;
  static std::string error;
  static std::once_flag once;
  std::call_once(once, [] {
    void* handle = nullptr;
    for (const char* name : {"libOSMesa.so.8", "libOSMesa.so"}) {
      handle = dlopen(name, RTLD_NOW | RTLD_LOCAL);
      if (handle != nullptr) break;
    }
    if (handle == nullptr) {
      const char* why = dlerror();
      error = std::string("cannot load libOSMesa.so.8 for off-screen rendering (") +
              (why != nullptr ? why : "not found") + "); install Debian's libosmesa6";
      return;
    }
    try {
      Resolve(handle, "OSMesaCreateContextAttribs", lib.create_context_attribs);
      Resolve(handle, "OSMesaDestroyContext", lib.destroy_context);
      Resolve(handle, "OSMesaMakeCurrent", lib.make_current);
      Resolve(handle, "OSMesaPixelStore", lib.pixel_store);
      Resolve(handle, "OSMesaGetProcAddress", lib.get_proc_address);
    } catch (const std::runtime_error& e) {
      error = e.what();
    }
  });
  if (!error.empty()) throw std::runtime_error(error);
  return lib;
}

std::string GlString(GLenum name) {
  const auto get = reinterpret_cast<GetStringFn>(Osmesa().get_proc_address("glGetString"));
  const GLubyte* s = get != nullptr ? get(name) : nullptr;
  return s != nullptr ? reinterpret_cast<const char*>(s) : "?";
}

}  // namespace

OsmesaContext::OsmesaContext(int width, int height)
    : width_(width), height_(height), handle_(std::make_unique<Handle>()) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("OsmesaContext: size must be positive, got " +
                                std::to_string(width) + "x" + std::to_string(height));
  }
  // core profile 3.3 or newer; Mesa 22 answers 4.5 on llvmpipe
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  handle_->context = Osmesa().create_context_attribs(attribs, nullptr);
  if (handle_->context == nullptr) {
    throw std::runtime_error(
        "OSMesaCreateContextAttribs failed to create an OpenGL 3.3 core-profile context "
        "(is libOSMesa from Mesa >= 12 with llvmpipe installed?)");
  }
  buffer_ = std::make_unique<std::uint8_t[]>(static_cast<std::size_t>(width) * height * 4);
  MakeCurrent();
  Osmesa().pixel_store(OSMESA_Y_UP, 0);  // row 0 of buffer_ is the top of the image
  description_ = GlString(GL_VERSION) + " / " + GlString(GL_RENDERER);
}

OsmesaContext::~OsmesaContext() {
  if (handle_ && handle_->context != nullptr) Osmesa().destroy_context(handle_->context);
}

void OsmesaContext::MakeCurrent() {
  if (!Osmesa().make_current(handle_->context, buffer_.get(), GL_UNSIGNED_BYTE, width_, height_)) {
    throw std::runtime_error("OSMesaMakeCurrent failed for a " + std::to_string(width_) + "x" +
                             std::to_string(height_) + " RGBA buffer");
  }
}

void OsmesaContext::Finish() {
  static const auto finish = reinterpret_cast<FinishFn>(Osmesa().get_proc_address("glFinish"));
  finish();
}

OsmesaContext::ProcAddress OsmesaContext::GetProcAddress(const char* name) {
  return reinterpret_cast<ProcAddress>(Osmesa().get_proc_address(name));
}

}  // namespace turnlab::render
