#include "render/frame_export.h"

#include <cstdio>
#include <memory>
#include <stdexcept>

#include "render/png_writer.h"

namespace turnlab::render {

std::string FrameFileName(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06d.png", index);
  return name;
}

std::filesystem::path FallbackFramesDir(const std::filesystem::path& video_path) {
  return video_path.parent_path() / (video_path.stem().string() + "_frames");
}

ExportResult ExportFrames(SceneRenderer& renderer, std::span<const FrameScene> frames,
                          const ExportOptions& options) {
  if (options.frames_dir.empty() && options.video_path.empty()) {
    throw std::invalid_argument("ExportFrames: give a frames folder, a video path or both");
  }
  if (frames.empty()) throw std::invalid_argument("ExportFrames: no frames to export");
  const int n = static_cast<int>(frames.size());
  ExportResult result;
  result.frames = n;
  std::string video_error;
  std::unique_ptr<VideoWriter> video;
  if (!options.video_path.empty()) {
    try {
      video = std::make_unique<VideoWriter>(options.video_path, renderer.options().width,
                                            renderer.options().height, options.video);
    } catch (const std::runtime_error& e) {
      video_error = e.what();
    }
  }
  if (!options.frames_dir.empty()) std::filesystem::create_directories(options.frames_dir);

  // one pass: every frame to the PNG folder and the encoder
  Image image;
  const bool want_png = !options.frames_dir.empty();
  if (want_png || video) {
    for (int i = 0; i < n; ++i) {
      renderer.RenderInto(frames[i], image);
      if (want_png) WritePng(options.frames_dir / FrameFileName(i), image, options.png_compression);
      if (video) {
        try {
          video->WriteFrame(image);
        } catch (const std::runtime_error& e) {
          video_error = e.what();
          video.reset();
          if (!want_png) break;
        }
      }
    }
  }
  if (video) {
    try {
      video->Close();
      result.video_path = options.video_path;
    } catch (const std::runtime_error& e) {
      video_error = e.what();
    }
  }
  if (want_png) result.frames_dir = options.frames_dir;
  if (video_error.empty()) return result;

  // the encode failed: keep the frames as PNGs
  result.status = ExportStatus::kEncodeFailed;
  if (!want_png) {
    result.frames_dir = FallbackFramesDir(options.video_path);
    std::filesystem::create_directories(result.frames_dir);
    for (int i = 0; i < n; ++i) {
      renderer.RenderInto(frames[i], image);
      WritePng(result.frames_dir / FrameFileName(i), image, options.png_compression);
    }
  }
  char fps[32];
  std::snprintf(fps, sizeof fps, "%.6g", options.video.fps);
  result.message = video_error + "; the " + std::to_string(n) + " frames are kept as PNG in " +
                   result.frames_dir.string() + " (encode them later with: ffmpeg -framerate " +
                   fps + " -i " + (result.frames_dir / "frame_%06d.png").string() +
                   " -c:v libx264 -pix_fmt yuv420p " + options.video_path.string() + ")";
  return result;
}

}  // namespace turnlab::render
