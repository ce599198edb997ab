// The planar state of a vehicle, shared by the traffic model, the ego car, planners and logs.
#pragma once

#include <cmath>

#include "common/pose.h"
#include "common/vec2.h"

namespace turnlab {

/// State of a vehicle at one instant. For the ego, `position` is the rear-axle centre (the
/// reference point of the bicycle model and of the ICMP planner); for oncoming vehicles it is the
/// centre of the footprint. Speed is along the heading (no reversing in turnlab).
struct VehicleState {
  double t = 0.0;         // [s] simulation time
  Vec2 position;          // [m] reference point, world frame
  double yaw = 0.0;       // [rad] heading, counter-clockwise from +x
  double speed = 0.0;     // [m/s] forward speed
  double accel = 0.0;     // [m/s^2] forward acceleration
  double yaw_rate = 0.0;  // [rad/s]
  double steer = 0.0;     // [rad] road-wheel steering angle (ego only)

  Pose2 pose() const { return {position, yaw}; }
  Vec2 velocity() const { return Heading(yaw) * speed; }
};

inline bool IsFinite(const VehicleState& s) {
  return std::isfinite(s.t) && IsFinite(s.position) && std::isfinite(s.yaw) &&
         std::isfinite(s.speed) && std::isfinite(s.accel) && std::isfinite(s.yaw_rate) &&
         std::isfinite(s.steer);
}

/// Dimensions of a vehicle's rectangular footprint.
struct VehicleBox {
  double length = 4.8;  // [m]
  double width = 1.85;  // [m]
};

}  // namespace turnlab
