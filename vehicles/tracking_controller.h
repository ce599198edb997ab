// Trajectory-tracking controller of the ego car (docs/design.md, "Ego vehicle"): turns a timed
// trajectory into Controls for the kinematic bicycle or the Bullet car.
//
// Lateral (rear-axle reference point, linearised pure pursuit with curvature feed-forward): with
// the rear axle's signed cross-track error e (positive left of the path), heading error
// psi = yaw - path heading and look-ahead l = max(lookahead_min_m, v * lookahead_time_s),
//   kappa = kappa_path(s) - heading_gain * 2 psi / l - lateral_gain * 2 e / l^2,
//   delta = atan(L * kappa).
// Plain pure pursuit (kappa = 2 sin(alpha) / l) is this law with both gains 1 and no
// feed-forward; it cuts an arc of radius R by about l^2 / (2R), which the feed-forward removes.
// In the distance domain the error obeys e'' + (2 k_h / l) e' + (2 k_e / l^2) e = 0 (damping
// ratio 0.71 at unit gains).
//
// Longitudinal: with the reference r = ref.At(current.t) and the station s of the rear axle's
// projection on ref.path,
//   a = accel_feedforward * r.accel + speed_kp (r.speed - v) + speed_ki * integral(r.speed - v)
//       + station_kp * (r.s - s),
// clamped to the vehicle's limits. When the reference stands still (r.speed < stop_speed_mps,
// r.accel <= 0) and the car has reached the reference station (r.s - s < stop_station_tol_m),
// it commands at least a firm brake of hold_decel_mps2 so the car stops and holds.
#pragma once

#include "common/trajectory.h"
#include "common/vehicle_state.h"
#include "vehicles/controls.h"
#include "vehicles/vehicle_params.h"

namespace turnlab::vehicles {

/// Errors of the last Compute call (diagnostics for tracking-error studies).
struct TrackingErrors {
  double lateral = 0.0;  // [m] rear axle left of the path
  double heading = 0.0;  // [rad] yaw - path heading
  double station = 0.0;  // [m] reference station - projected station (positive: car behind)
  double speed = 0.0;    // [m/s] reference speed - speed
};

class TrackingController {
 public:
  TrackingController(const ControllerParams& cp, const VehicleParams& vp);

  /// The command for the rear-axle state `current` following `ref` (non-empty, with a path of at
  /// least two points), `dt` [s] (> 0) being the control period (integrates the speed error).
  /// The projection searches near the previous foot point while `ref.path` stays the same
  /// object with the same size, the whole path otherwise. Allocation-free.
  Controls Compute(const Trajectory& ref, const VehicleState& current, double dt);
  /// Clears the speed-error integral and the projection memory (call on a new run).
  void Reset();

  const TrackingErrors& errors() const { return errors_; }

 private:
  ControllerParams cp_;
  VehicleParams vp_;
  double speed_integral_ = 0.0;  // [m]
  double last_s_ = 0.0;          // [m]
  const void* last_path_ = nullptr;
  std::size_t last_path_size_ = 0;
  TrackingErrors errors_;
};

}  // namespace turnlab::vehicles
