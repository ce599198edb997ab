// turnlab render RUN_DIR: renders a finished run from its logs, without simulating again.
#include <memory>
#include <string>

#include "app/cli.h"
#include "app/run_scene.h"

namespace turnlab::app {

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
