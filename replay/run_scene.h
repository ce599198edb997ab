// Reading a run folder back (docs/outputs.md) and turning it into render scenes: the static
// scene from the intersection geometry in scene.json, and one FrameScene per video frame from
// ego.csv, tracks.csv, drivers.csv and plans.jsonl. `turnlab run --video` and `turnlab render`
// both render through RenderRunFolder(), so live and from-logs videos are the same by
// construction.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "render/frame_export.h"
#include "render/scene.h"
#include "render/scene_renderer.h"
#include "sim/scenario.h"
#include "world/intersection.h"

namespace turnlab::replay {

/// What scene.json holds: the geometry and constants a run is drawn with.
struct SceneInfo {
  std::string scenario;  // scenario name
  std::string planner;   // planner name
  world::IntersectionParams intersection;
  double ego_length_m = 4.8;
  double ego_width_m = 1.85;
  double ego_height_m = 1.45;
  double ego_rear_overhang_m = 1.0;
  double ego_wheel_radius_m = 0.33;
  double threshold_h_mps2 = -0.15;  // the planner's H [m/s^2], paper eq. 4
};

/// One ego.csv row (100 Hz): rear-axle state and the Bullet poses of the body and wheels.
struct EgoRow {
  double t = 0.0;      // [s]
  double x = 0.0;      // [m] rear-axle reference point
  double y = 0.0;      // [m]
  double speed = 0.0;  // [m/s]
  render::Vec3 chassis;
  render::Quaternion chassis_orientation;
  std::array<render::WheelPose, 4> wheels;  // FL, FR, RL, RR
};

/// One tracks.csv row (10 Hz), footprint centre.
struct TrackRow {
  double t = 0.0;  // [s] timestamp_ms / 1000
  int id = 0;
  double x = 0.0, y = 0.0, vx = 0.0, vy = 0.0, psi = 0.0, length = 0.0, width = 0.0;
};

/// One drivers.csv row (10 Hz).
struct DriverRow {
  double t = 0.0;
  int id = 0;
  std::string decision;  // none | yield | preempt
  double a_c = -999.0;   // [m/s^2], -999 undefined
};

/// One plans.jsonl line (10 Hz).
struct PlanRow {
  double t = 0.0;
  std::string decision;  // go | yield
  int cooperating_vehicle = 0;
  std::vector<int> predicted_preempt;
  std::string message;
  std::vector<Vec2> conflict_points;              // of every candidate
  std::vector<std::array<double, 4>> trajectory;  // [t, x, y, speed]
};

struct ReplayRun {
  SceneInfo scene;
  std::vector<EgoRow> ego;
  std::vector<TrackRow> tracks;  // oncoming vehicles only (track 0, the ego, is left out)
  std::vector<DriverRow> drivers;
  std::vector<PlanRow> plans;
  double duration_s = 0.0;  // summary.json duration_s
};

/// Serialises the scene information of `scenario` as scene.json text.
std::string SceneJson(const sim::Scenario& scenario);

/// Reads scene.json, ego.csv, tracks.csv, drivers.csv, plans.jsonl and summary.json of the run
/// folder `dir`. Throws logs::RunFolderError naming the file and line (e.g. "out/x/ego.csv:12:
/// column y:
/// \"abc\" is not a number") for missing or malformed files.
ReplayRun ReadRunFolder(const std::filesystem::path& dir);

/// The static scene of the intersection: grass, sidewalks, asphalt cross (box_half() wide),
/// medians, lane lines, edge lines, stop lines (at stop_line_distance()) and crosswalks on all
/// four legs.
render::StaticScene ToStaticScene(const world::Intersection& intersection);

/// The frame at time `t` [s]: the ego from the nearest ego.csv row (chassis pose and wheels),
/// oncoming vehicles interpolated between the 10 Hz tracks.csv rows and tinted by their driver's
/// decision, the cooperating vehicle of the latest plan at t highlighted, the plan's remaining
/// trajectory as the path, its conflict points, and the HUD.
render::FrameScene ToFrameScene(const ReplayRun& run, double t);

/// Frames k / fps for k = 0 .. floor(duration * fps) (duration: the last ego.csv time).
std::vector<render::FrameScene> ToFrameScenes(const ReplayRun& run, double fps);

}  // namespace turnlab::replay
