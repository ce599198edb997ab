// The physics world: Bullet's btDiscreteDynamicsWorld with a ground plane z = 0, one ego car
// (vehicles/raycast_vehicle.h) and kinematic boxes for the oncoming vehicles, moved by the
// traffic model (docs/design.md, "Ego vehicle"). World frame = turnlab's world frame (x east,
// y north) with z up. Fixed step (100 Hz by default, two 1/200 s substeps). Single-threaded:
// the same creation order and inputs give bit-identical states.
#pragma once

#include <memory>
#include <vector>

#include "common/pose.h"
#include "common/vec2.h"
#include "common/vehicle_state.h"
#include "vehicles/raycast_vehicle.h"
#include "vehicles/vehicle_params.h"

namespace turnlab::vehicles {

/// A contact between the ego's body and a kinematic box.
struct Contact {
  int box_id = -1;     // id from AddKinematicBox
  double t = 0.0;      // [s] world time at the end of the substep that found it
  Vec2 point;          // [m] contact point on the box, world frame
  double depth = 0.0;  // [m] penetration depth (>= 0)
};

class BulletWorld {
 public:
  /// A world stepping `physics_dt` [s] (> 0) per Step() in `substeps` (>= 1) fixed substeps,
  /// its clock starting at `start_time` [s]. Throws std::invalid_argument on bad arguments.
  explicit BulletWorld(double physics_dt = 0.01, int substeps = 2, double start_time = 0.0);
  ~BulletWorld();
  BulletWorld(const BulletWorld&) = delete;
  BulletWorld& operator=(const BulletWorld&) = delete;

  /// Adds a kinematic box (an oncoming vehicle: mass 0, moved only by SetKinematicPose) of the
  /// footprint `box` and `height` [m] standing on the ground, its footprint centre at
  /// `center_pose`. Returns its id (0, 1, 2, ... in creation order).
  int AddKinematicBox(const VehicleBox& box, double height, const Pose2& center_pose);
  /// Moves box `id` to `center_pose` (takes effect in the next Step; Bullet derives the box's
  /// velocity from the move). Throws std::out_of_range for an unknown id.
  void SetKinematicPose(int id, const Pose2& center_pose);
  /// Removes box `id`. Throws std::out_of_range for an unknown id.
  void RemoveKinematicBox(int id);

  /// Adds the ego car with parameters `p` (validated: throws std::invalid_argument naming the
  /// field) at `start` (rear-axle position, yaw, speed >= 0, steer): the car starts settled on
  /// its suspension at static equilibrium and moving at start.speed with its wheels spinning.
  /// Only one ego per world: a second call throws std::logic_error.
  RaycastVehicle& AddEgo(const VehicleParams& p, const VehicleState& start);
  /// The ego, or nullptr before AddEgo.
  RaycastVehicle* ego();

  /// Applies the ego's controls (steering rate limit over physics_dt, forces per substep) and
  /// advances the world by physics_dt; records ego-box contacts after every substep.
  void Step();
  /// World time [s] = start_time + steps * physics_dt.
  double time() const;
  double physics_dt() const;

  /// The ego-box contacts (distance <= 0) found since the previous call, at most one per box and
  /// substep (the deepest point), in time order.
  std::vector<Contact> TakeContacts();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace turnlab::vehicles
