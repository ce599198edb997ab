// The ego car as a Bullet btRaycastVehicle (docs/design.md, "Ego vehicle", docs/dependencies.md).
// The car is created and owned by a BulletWorld (vehicles/bullet_world.h); Bullet stays behind the
// pimpl. World frame: x east, y north, z up; yaw counter-clockwise from +x.
//
// Chassis layout: the rigid body's origin is the centre of mass, on the centre line at the middle
// of the wheelbase and cg_height_m above the ground at rest. The visible body is a box
// length_m x width_m x (height_m - kBodyClearance) whose bottom sits kBodyClearance above the
// ground at rest; the rear bumper is rear_overhang_m behind the rear axle.
#pragma once

#include <array>
#include <memory>

#include "common/vehicle_state.h"
#include "vehicles/controls.h"
#include "vehicles/vehicle_params.h"

namespace turnlab::vehicles {

/// A rigid-body pose in the world frame: position [m] and unit quaternion (w, x, y, z).
struct Pose3 {
  double x = 0.0, y = 0.0, z = 0.0;
  double qw = 1.0, qx = 0.0, qy = 0.0, qz = 0.0;
};

class BulletWorld;

class RaycastVehicle {
 public:
  /// Height of the body box's bottom above the ground at rest [m].
  static constexpr double kBodyClearance = 0.30;
  /// Below this forward speed [m/s] a braking (accel <= 0) command holds the car at standstill.
  static constexpr double kHoldSpeed = 0.1;

  RaycastVehicle(const RaycastVehicle&) = delete;
  RaycastVehicle& operator=(const RaycastVehicle&) = delete;
  ~RaycastVehicle();

  /// Sets the command applied from the next BulletWorld::Step on. accel [m/s^2] is clamped to
  /// [-max_decel_mps2, max_accel_mps2] and becomes, per substep, a drive force m*a + rolling
  /// resistance + drag on all four wheels, or (when that force is negative) a brake impulse;
  /// below kHoldSpeed a command accel <= 0 holds the car still. steer [rad] (road-wheel angle of
  /// the equivalent bicycle, positive left) is clamped to max_steer_rad and reached at most at
  /// max_steer_rate_radps; the front wheels get Ackermann angles.
  void SetControls(const Controls& u);
  const Controls& controls() const;

  /// The planar state: rear-axle centre, yaw, forward speed along the chassis' forward axis,
  /// accel (low-pass filtered derivative of speed, time constant 0.05 s), yaw rate, actual steer
  /// of the equivalent bicycle, t = the world time. Non-finite when the simulation blew up:
  /// check IsHealthy() or IsFinite().
  VehicleState state() const;
  /// Pose of the centre of the body box (see the header comment), world frame.
  Pose3 chassis_pose() const;
  /// Poses of the wheel centres, with spin and steering, order FL, FR, RL, RR.
  std::array<Pose3, 4> wheel_poses() const;
  const VehicleParams& params() const;
  /// False once the chassis pose or velocity is non-finite; the run must stop.
  bool IsHealthy() const;

 private:
  friend class BulletWorld;
  struct Impl;
  explicit RaycastVehicle(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace turnlab::vehicles
