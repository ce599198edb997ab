// The render flags of `turnlab run` and `turnlab render` (--video, --frames, --camera, --size,
// --fps, --msaa, --preset) and the rendering of a run folder they ask for.
#pragma once

#include <filesystem>
#include <string>

#include "app/cli.h"
#include "render/scene_renderer.h"
#include "world/intersection.h"

namespace turnlab::app {

/// Render flags shared by `turnlab run` and `turnlab render`, as typed.
struct RenderFlags {
  std::string video;                // --video FILE.mp4
  std::string frames;               // --frames DIR
  std::string camera = "birdseye";  // --camera
  std::string size = "1280x720";    // --size WxH
  std::string fps = "30";           // --fps
  std::string preset = "veryfast";  // --preset (libx264)
  int msaa = 1;                     // --msaa samples (1: edge fringes only, 4: full 4x MSAA)
  bool benchmark = false;           // --benchmark (render only)

  bool wanted() const { return !video.empty() || !frames.empty(); }
};

/// Render options for `flags` and the run's intersection (bird's-eye view framed on the turn,
/// from its stop-line distance). Throws BadInput naming the flag (--size, --fps, --camera) for a
/// bad value.
render::RenderOptions ParseRenderOptions(const RenderFlags& flags,
                                         const world::Intersection& intersection);
/// The --fps value; throws BadInput naming --fps unless it is a number in [1, 240].
double ParseFps(const std::string& text);

/// Renders the run folder `dir`, read by logs::ReadRunFolder, as asked by `flags` (video and/or
/// PNG frames); prints what was written. Returns 0, or 1 after printing the error when the video
/// could not be encoded (the PNG frames are kept). Throws BadInput for bad flags,
/// logs::RunFolderError ("FILE:LINE: what") for a malformed run folder or one without ego rows,
/// sim::ScenarioError for a bad scenario.yaml (all std::invalid_argument: exit 2).
int RenderRunFolder(const std::filesystem::path& dir, const RenderFlags& flags);

/// Adds --video, --frames, --camera, --size, --fps to `cmd`, stored in `flags`.
void AddRenderFlags(CLI::App& cmd, RenderFlags& flags);

/// Registers `turnlab render RUN_DIR` (app/render_commands.cpp).
void AddRenderCommands(CLI::App& app, Action& action);

}  // namespace turnlab::app
