// Rollouts of the ego car driven by the TrackingController along a timed trajectory, with either
// vehicle model behind the same signature: the Bullet raycast car (dynamics-aware validation,
// docs/design.md, ICMP step 8) or the kinematic bicycle. Both run the controller at the physics
// rate (100 Hz) and record states every record_dt.
#pragma once

#include <vector>

#include "common/trajectory.h"
#include "common/vehicle_state.h"
#include "vehicles/vehicle_params.h"

namespace turnlab::vehicles {

/// Drives a fresh BulletWorld (only the ego, started settled at `start`, clock at start.t) with
/// the TrackingController along `ref` for `duration` [s] (>= 0) at 100 Hz. Returns the rear-axle
/// states at start.t, start.t + record_dt, ... up to start.t + duration (record_dt [s] is
/// rounded to a whole number of 0.01 s steps, at least one). Stops early, with the states so
/// far, if the simulation becomes non-finite. Deterministic. Throws std::invalid_argument for
/// invalid parameters.
std::vector<VehicleState> RolloutBullet(const VehicleParams& vp, const ControllerParams& cp,
                                        const VehicleState& start, const Trajectory& ref,
                                        double duration, double record_dt = 0.1);

/// The same with the kinematic bicycle (StepKinematicBicycle at 0.01 s) in place of Bullet.
std::vector<VehicleState> RolloutKinematic(const VehicleParams& vp, const ControllerParams& cp,
                                           const VehicleState& start, const Trajectory& ref,
                                           double duration, double record_dt = 0.1);

}  // namespace turnlab::vehicles
