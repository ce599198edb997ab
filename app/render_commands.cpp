// turnlab render RUN_DIR: renders a finished run from its logs, without simulating again.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "app/cli.h"
#include "app/render_flags.h"
#include "common/format.h"
#include "logs/run_folder.h"
#include "render/frame_export.h"
#include "replay/run_scene.h"
#include "sim/simulation.h"

namespace turnlab::app {

namespace fs = std::filesystem;
using replay::ToFrameScenes;
using replay::ToStaticScene;

constexpr double kMaxFrames = 108001;  // frames of one render: 3600 s at 30 frames/s

double ParseFps(const std::string& text) {
  double fps = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), fps);
  if (ec != std::errc() || end != text.data() + text.size() || !(fps >= 1.0 && fps <= 240.0)) {
    throw BadInput("--fps " + text + ": expected frames per second from 1 to 240");
  }
  return fps;
}

render::RenderOptions ParseRenderOptions(const RenderFlags& flags,
                                         const world::Intersection& intersection) {
  render::RenderOptions o;
  {
    const std::string& s = flags.size;
    const std::size_t x = s.find('x');
    int w = 0, h = 0;
    bool ok = x != std::string::npos;
    if (ok) {
      const auto r1 = std::from_chars(s.data(), s.data() + x, w);
      const auto r2 = std::from_chars(s.data() + x + 1, s.data() + s.size(), h);
      ok = r1.ec == std::errc() && r1.ptr == s.data() + x && r2.ec == std::errc() &&
           r2.ptr == s.data() + s.size() && x > 0;
    }
    if (!ok || w < 16 || h < 16 || w > 8192 || h > 8192 || w % 2 != 0 || h % 2 != 0) {
      throw BadInput("--size " + s +
                     ": expected WIDTHxHEIGHT, even numbers from 16 to 8192 (yuv420p), e.g. "
                     "1280x720");
    }
    o.width = w;
    o.height = h;
  }
  try {
    render::ParseCameraMode(flags.camera);
  } catch (const std::invalid_argument&) {
    throw BadInput("--camera " + flags.camera + ": expected birdseye or chase");
  }
  o.camera.mode = flags.camera;
  if (flags.msaa != 1 && flags.msaa != 2 && flags.msaa != 4 && flags.msaa != 8) {
    throw BadInput("--msaa " + std::to_string(flags.msaa) + ": expected 1, 2, 4 or 8 samples");
  }
  o.msaa_samples = flags.msaa;
  {
    render::VideoOptions v;
    v.preset = flags.preset;
    if (!ValidateFields(v).empty()) {
      throw BadInput("--preset " + flags.preset +
                     ": expected one of ultrafast superfast veryfast faster fast medium slow");
    }
  }
  // bird's-eye framing: the box, the ego's approach and the oncoming lanes before the turn
  const double stop = intersection.stop_line_distance();
  o.camera.center_x = -0.35 * stop;
  o.camera.center_y = -0.05 * stop;
  o.camera.half_extent = 2.6 * stop;
  return o;
}

int RenderRunFolder(const fs::path& dir, const RenderFlags& flags) {
  const double fps = ParseFps(flags.fps);
  const sim::RunLog log = logs::ReadRunFolder(dir);  // RunFolderError: FILE:LINE, exit 2
  if (log.ego.empty()) throw logs::RunFolderError((dir / "ego.csv").string() + ": no rows");
  const world::Intersection intersection = sim::MakeIntersection(log.scenario);
  const render::RenderOptions options = ParseRenderOptions(flags, intersection);
  // every frame is built before drawing: bound them (an hour of run at 30 frames/s fits)
  const double frame_count = std::floor(log.ego.back().state.t * fps) + 1.0;
  if (frame_count > kMaxFrames) {
    throw BadInput((dir / "ego.csv").string() + ": the run lasts " +
                   FormatG(log.ego.back().state.t, 6) + " s, " + FormatG(frame_count, 6) +
                   " frames at " + FormatG(fps, 6) + " frames/s; expected at most " +
                   FormatG(kMaxFrames, 6) + " frames: lower --fps");
  }
  const std::vector<render::FrameScene> frames = ToFrameScenes(log, fps);
  render::SceneRenderer renderer(options, ToStaticScene(intersection));

  if (flags.benchmark) {
    using Clock = std::chrono::steady_clock;
    render::Image image;
    double best = 1e300;
    for (int pass = 0; pass < 3; ++pass) {
      const auto t0 = Clock::now();
      for (const auto& f : frames) renderer.RenderInto(f, image);
      best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
    }
    std::printf(
        "benchmark: %zu frames at %dx%d, %s: render + read-back %.1f frames/s (best of 3)\n",
        frames.size(), options.width, options.height, options.camera.mode.c_str(),
        frames.size() / best);
    if (flags.video.empty()) return kExitOk;
  }

  render::ExportOptions eo;
  eo.frames_dir = flags.frames;
  eo.video_path = flags.video;
  eo.video.fps = fps;
  eo.video.preset = flags.preset;
  const auto t0 = std::chrono::steady_clock::now();
  const render::ExportResult result = render::ExportFrames(renderer, frames, eo);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!result.ok()) {
    std::fprintf(stderr, "error: %s\n", result.message.c_str());
    return kExitRunError;
  }
  if (!result.video_path.empty()) {
    std::printf("  video %s: %d frames, %dx%d, %g frames/s, %s camera\n",
                result.video_path.string().c_str(), result.frames, options.width, options.height,
                fps, options.camera.mode.c_str());
  }
  if (!result.frames_dir.empty()) {
    std::printf("  PNG frames in %s: %d\n", result.frames_dir.string().c_str(), result.frames);
  }
  if (flags.benchmark) {
    std::printf("benchmark: exported %d frames in %.2f s: %.1f frames/s end to end\n",
                result.frames, secs, result.frames / secs);
  }
  return kExitOk;
}

void AddRenderFlags(CLI::App& cmd, RenderFlags& flags) {
  cmd.add_option("--video", flags.video, "Write an H.264 MP4 video of the run here");
  cmd.add_option("--frames", flags.frames, "Write PNG frames frame_000000.png, ... into DIR");
  cmd.add_option("--camera", flags.camera, "Camera: birdseye (top-down) or chase (behind the ego)")
      ->capture_default_str();
  cmd.add_option("--size", flags.size, "Video size WIDTHxHEIGHT (even numbers)")
      ->capture_default_str();
  cmd.add_option("--fps", flags.fps, "Video frames per second (1 to 240)")->capture_default_str();
  cmd.add_option("--msaa", flags.msaa,
                 "Anti-aliasing samples: 1 smooths edges in the bird's-eye view, 4 everything "
                 "(~5x slower on llvmpipe)")
      ->capture_default_str();
  cmd.add_option("--preset", flags.preset, "libx264 preset (ultrafast encodes ~3x faster)")
      ->capture_default_str();
}

void AddRenderCommands(CLI::App& app, Action& action) {
  auto dir = std::make_shared<std::string>();
  auto flags = std::make_shared<RenderFlags>();
  CLI::App* render =
      app.add_subcommand("render", "Render a finished run from its logs (video and/or frames)");
  render->add_option("run_dir", *dir, "Run folder written by turnlab run")->required();
  AddRenderFlags(*render, *flags);
  render->add_flag("--benchmark", flags->benchmark,
                   "Time render + read-back of every frame (best of 3 passes), and the export "
                   "when --video is given");
  render->callback([&action, dir, flags] {
    action = [dir, flags] {
      if (!flags->wanted() && !flags->benchmark) {
        throw BadInput("render: give --video FILE.mp4 and/or --frames DIR");
      }
      return RenderRunFolder(*dir, *flags);
    };
  });
}

}  // namespace turnlab::app
