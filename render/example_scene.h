// A self-contained example: a four-leg intersection and a left-turn interaction over time, used
// by the render benchmark, the docs' figures and as a template for converting world/ geometry
// and sim/ logs into scenes. Right-hand traffic; the ego approaches from the south and turns left
// (west) across the southbound oncoming lanes.
#pragma once

#include "render/scene.h"

namespace turnlab::render {

struct ExampleIntersection {
  int lanes = 3;                 // approach lanes = exit lanes per leg
  double lane_width = 3.5;       // [m]
  double median_width = 2.0;     // [m]
  double leg_length = 90.0;      // [m] from the centre to the end of each leg
  double sidewalk_width = 3.0;   // [m]
  double crosswalk_depth = 4.0;  // [m]
};

/// Asphalt cross with sidewalks, medians, dashed lane lines, edge lines, stop lines and zebra
/// crosswalks on each leg of `geometry`, centred at the origin.
StaticScene MakeExampleIntersection(const ExampleIntersection& geometry = {});

/// The interaction at time `t` [s] (0..10): the ego turning left along its planned path, about
/// 15 vehicles (oncoming in three lanes with a cooperating, a yielding and a preempting one,
/// cross traffic waiting), sampled conflict points and a full HUD.
FrameScene MakeExampleFrame(double t, const ExampleIntersection& geometry = {});

}  // namespace turnlab::render
