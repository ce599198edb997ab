// Kinematic bicycle model of the ego car with its reference point at the rear-axle centre:
//   x' = v cos(yaw),  y' = v sin(yaw),  yaw' = v tan(delta) / L,  v' = a,
// with the steering angle delta rate-limited by max_steer_rate_radps and clamped to
// max_steer_rad, a clamped to [-max_decel_mps2, max_accel_mps2] and v never negative.
#pragma once

#include "common/vehicle_state.h"
#include "vehicles/controls.h"
#include "vehicles/vehicle_params.h"

namespace turnlab::vehicles {

/// Advances the rear-axle state `s` by `dt` [s] (>= 0) under the command `u` held constant over
/// the step. The steering angle moves from s.steer toward the clamped u.steer at most
/// max_steer_rate_radps; the acceleration is clamped to the vehicle's limits and the car stops at
/// v = 0 (it never reverses). While the steering angle is constant the step is exact: the car
/// runs along a circular arc (or a line) whatever its speed profile; while the steering angle
/// ramps, the remaining part is integrated with RK4 (error O(dt^5)). Fills t (= s.t + dt), the
/// pose, speed, accel (the applied acceleration at the end of the step, 0 once stopped),
/// yaw_rate (v tan(delta) / L at the end of the step) and steer. Pure function.
VehicleState StepKinematicBicycle(const VehicleState& s, const Controls& u, const VehicleParams& p,
                                  double dt);

}  // namespace turnlab::vehicles
