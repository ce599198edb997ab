// Time-optimal speed along a path under speed, lateral-acceleration and longitudinal limits,
// by the classic forward-backward pass over stations: the motion of the baselines that follow a
// fixed reference path (gap acceptance; the potential field chooses its own speed).
#pragma once

#include <optional>

#include "common/path.h"
#include "common/trajectory.h"

namespace turnlab::planner {

struct PathSpeedLimits {
  double max_speed = 10.0;         // [m/s]
  double max_lateral_accel = 2.5;  // [m/s^2] speed is capped at sqrt(a_lat / |kappa|)
  double accel = 1.5;              // [m/s^2] comfortable acceleration
  double decel = 2.0;              // [m/s^2] comfortable deceleration
};

/// A trajectory from station s0 at speed v0 (absolute time t0) along `path` for `horizon` [s],
/// as fast as the limits allow, standing still from `stop_s` on when given. When v0 exceeds what
/// a comfortable stop allows, it brakes at the deceleration the distance needs.
Trajectory FastestAlongPath(const Path& path, double s0, double v0, const PathSpeedLimits& limits,
                            double t0, double horizon, std::optional<double> stop_s = {},
                            double dt = 0.1);

/// The least time [s] to drive `path` from station s0 at speed v0 to station s1 (s1 > s0) under
/// the limits, by the forward-backward pass without jerk bounds: the lower bound of every
/// planner's free-flow time on that stretch (`turnlab free-flow` prints it).
double MinimumTime(const Path& path, double s0, double s1, double v0,
                   const PathSpeedLimits& limits);

}  // namespace turnlab::planner
