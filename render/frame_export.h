// Rendering a sequence of frames to PNG files and/or an MP4 video.
#pragma once

#include <filesystem>
#include <span>
#include <string>

#include "render/scene.h"
#include "render/scene_renderer.h"
#include "render/video_writer.h"

namespace turnlab::render {

struct ExportOptions {
  std::filesystem::path frames_dir;  // PNG frames frame_000000.png, ... here when not empty
  std::filesystem::path video_path;  // an MP4 here when not empty
  VideoOptions video;
  int png_compression = 3;  // zlib level 0..9
};

enum class ExportStatus {
  kOk,
  kEncodeFailed,  // the video could not be made; the PNG frames were kept (see message)
};

struct ExportResult {
  ExportStatus status = ExportStatus::kOk;
  int frames = 0;                    // frames rendered
  std::filesystem::path frames_dir;  // where PNG frames were written; empty when none
  std::filesystem::path video_path;  // the video written; empty when none
  std::string message;               // what failed and where the frames are

  bool ok() const { return status == ExportStatus::kOk; }
};

/// The file name of PNG frame `index` in a frames folder: "frame_000042.png".
std::string FrameFileName(int index);

/// The folder that keeps the PNG frames when the video at `video_path` cannot be encoded and no
/// frames folder was asked for: "<video stem>_frames" beside the video.
std::filesystem::path FallbackFramesDir(const std::filesystem::path& video_path);

/// Renders `frames` in order with `renderer` to PNG frames in options.frames_dir and/or an MP4 at
/// options.video_path. When the video cannot be made (ffmpeg missing, failing or killed) the
/// frames are kept as PNGs, in frames_dir or FallbackFramesDir(video_path) (rendered again if
/// needed: rendering is deterministic), and the result says kEncodeFailed with a message naming
/// the folder and ffmpeg's error. Throws std::invalid_argument when neither output is given or
/// `frames` is empty, std::runtime_error when a PNG cannot be written (naming the path).
ExportResult ExportFrames(SceneRenderer& renderer, std::span<const FrameScene> frames,
                          const ExportOptions& options);

}  // namespace turnlab::render
