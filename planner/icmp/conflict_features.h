// The inputs of the conflict-point Gaussian mixtures (paper §3.4; docs/design.md, "ICMP planner"
// step 3), shared by the planner and the naturalistic-data generator so both read one
// definition. Frame: the ego's approach frame, x along the approach lane's heading, y to its
// left. Δx, Δy = oncoming front bumper − ego reference point (rear axle); b_l = ego heading −
// approach heading in (−π, π]. The following model adds d_f, v_f: bumper-to-bumper gap to and
// speed of the preceding vehicle in the same lane.
#pragma once

#include <array>
#include <string_view>

#include "common/vehicle_state.h"
#include "planner/planner.h"
#include "world/intersection.h"

namespace turnlab::planner {

struct ConflictFeatures {
  double v_l = 0.0;        // [m/s] ego speed
  double b_l = 0.0;        // [rad] ego heading relative to the approach heading
  double dx = 0.0;         // [m] oncoming front bumper - ego, along the approach
  double dy = 0.0;         // [m] the same, to the left of the approach
  double v_s = 0.0;        // [m/s] oncoming speed
  bool following = false;  // a preceding vehicle counts (following model)
  double d_f = 0.0;        // [m] gap to the preceding vehicle (following model)
  double v_f = 0.0;        // [m/s] its speed

  /// The value of the feature named `name` (v_l, b_l, dx, dy, v_s, d_f, v_f); NaN otherwise.
  double Get(std::string_view name) const;
};

/// Range within which a preceding vehicle makes a vehicle a "following" one [m].
inline constexpr double kFollowerRange = 60.0;

/// Features of oncoming vehicle `v` for an ego in state `ego`; `preceding` is the vehicle ahead
/// of `v` in its lane that has not cleared the ego's path (nullptr if none or farther than
/// kFollowerRange).
ConflictFeatures ComputeConflictFeatures(const VehicleState& ego, const OncomingObservation& v,
                                         const OncomingObservation* preceding,
                                         const world::Intersection& intersection);

}  // namespace turnlab::planner
