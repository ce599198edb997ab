// A run log as render scenes: the static scene from the intersection geometry
// (world::Intersection), and one FrameScene per video frame from the log's ego samples, oncoming
// vehicles (with their drivers' decisions and a_c) and plans. `turnlab run --video` and `turnlab
// render` both render the run folder read back by logs::ReadRunFolder (logs/run_folder.h), so
// live and from-logs videos are the same by construction.
#pragma once

#include <vector>

#include "render/scene.h"
#include "sim/run_log.h"
#include "sim/scenario.h"
#include "world/intersection.h"

namespace turnlab::replay {

/// The static scene of the intersection: grass, sidewalks, asphalt cross (box_half() wide),
/// medians, lane lines, edge lines, stop lines (at stop_line_distance()) and crosswalks on all
/// four legs.
render::StaticScene ToStaticScene(const world::Intersection& intersection);

/// The frame at time `t` [s]: the ego from the nearest ego sample (Bullet chassis pose and
/// wheels), the oncoming vehicles interpolated between the 10 Hz recording instants and tinted by
/// their driver's decision, the cooperating vehicle of the latest plan at t highlighted, the
/// plan's remaining trajectory as the path, its candidates' conflict points, and the HUD (with
/// the scenario's planner name and threshold H). `log.ego` must not be empty.
render::FrameScene ToFrameScene(const sim::RunLog& log, double t);

/// Frames k / fps for k = 0 .. floor(T * fps), T the time of the last ego sample; none when the
/// log has no ego sample.
std::vector<render::FrameScene> ToFrameScenes(const sim::RunLog& log, double fps);

}  // namespace turnlab::replay
