// H.264 video from rendered frames, by piping raw RGBA to an ffmpeg child process.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "common/fields.h"
#include "render/image.h"

namespace turnlab::render {

struct VideoOptions {
  double fps = 30.0;                // [frames/s]
  std::string ffmpeg = "ffmpeg";    // executable: a name searched on PATH, or a path
  std::string preset = "veryfast";  // libx264 preset

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"fps", "1/s", "video frame rate", Range::Closed(1.0, 240.0)}, fps);
    v(FieldInfo{"ffmpeg", "", "ffmpeg executable (name on PATH or path)"}, ffmpeg);
    v(FieldInfo{"preset",
                "",
                "libx264 preset",
                Range::Any(),
                {"ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow"}},
      preset);
  }
};

/// The full path of `program` (itself when it contains a '/'), searched on PATH; empty when
/// there is no such executable file.
std::filesystem::path FindExecutable(const std::string& program);

/// RAII writer of an MP4 (H.264, yuv420p) fed frame by frame. It runs
///   ffmpeg -y -f rawvideo -pix_fmt rgba -s WxH -r FPS -i - -c:v libx264 -preset P
///          -pix_fmt yuv420p -f mp4 <output>.partial
/// without a shell, and renames the result to `output` only when ffmpeg succeeded, so a failed
/// encode never leaves a truncated video. ffmpeg's stderr is captured and quoted in errors.
/// A writer thread feeds the pipe, so the caller renders the next frame while ffmpeg reads
/// this one (one frame in flight, one queued).
class VideoWriter {
 public:
  /// Starts ffmpeg. Throws std::invalid_argument for odd or non-positive sizes (yuv420p needs
  /// even ones) or invalid options, std::runtime_error when the ffmpeg executable is not found
  /// ("ffmpeg not found: ...") or cannot be started.
  VideoWriter(const std::filesystem::path& output, int width, int height,
              const VideoOptions& options = {});
  /// Closes the pipe and waits for ffmpeg if Close() was not called; never throws (a failed
  /// encode is then only visible as the missing output file).
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  /// Queues one frame (copied). Precondition: image is width x height. Throws
  /// std::invalid_argument for a size mismatch, std::runtime_error (quoting ffmpeg's stderr)
  /// once ffmpeg has stopped reading (noticed at this call or, at the latest, at Close()).
  void WriteFrame(const Image& image);

  /// Ends the stream, waits for ffmpeg and moves the video to `output`. Throws
  /// std::runtime_error with ffmpeg's exit status and stderr when the encode failed.
  /// Calling it again does nothing.
  void Close();

  int frames_written() const { return frames_; }
  const std::filesystem::path& output() const { return output_; }

 private:
  // closes the pipe, waits; returns an empty string on success, else the error text
  std::string Finish();
  void WriterLoop();

  std::filesystem::path output_;
  std::filesystem::path partial_;
  int width_;
  int height_;
  int frames_ = 0;
  int pid_ = -1;
  int stdin_fd_ = -1;
  int stderr_fd_ = -1;
  bool closed_ = false;

  // hand-over to the writer thread
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<std::uint8_t> queued_;  // the next frame to send
  bool has_queued_ = false;
  bool stop_ = false;
  bool write_failed_ = false;
  std::thread writer_;
};

}  // namespace turnlab::render
