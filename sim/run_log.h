// Everything a run records, in memory, before it is written out (logs/outputs.h) or scored.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "common/trajectory.h"
#include "common/vehicle_state.h"
#include "planner/drivability.h"
#include "planner/planner.h"
#include "sim/scenario.h"
#include "vehicles/controls.h"
#include "vehicles/raycast_vehicle.h"
#include "vehicles/tracking_controller.h"
#include "world/driver_model.h"

namespace turnlab::sim {

enum class RunStatus { kCompleted, kCollision, kTimeout, kError };
std::string_view ToString(RunStatus s);

/// The ego at one physics step (100 Hz).
struct EgoSample {
  VehicleState state;                     // rear-axle reference point; state.t is the time
  vehicles::Controls controls;            // command applied from this step on
  vehicles::Pose3 chassis;                // body box centre, for rendering
  std::array<vehicles::Pose3, 4> wheels;  // FL, FR, RL, RR
  TrajectoryPoint reference;              // the current plan at state.t
  vehicles::TrackingErrors errors;        // of the tracking controller at this step
  double path_s = 0.0;                    // [m] station on the nominal path
};

/// An oncoming vehicle at one recording instant (10 Hz).
struct VehicleSample {
  double t = 0.0;
  int id = 0;
  int lane = 0;
  double s = 0.0;      // [m] front-bumper station along its lane
  VehicleState state;  // footprint centre
  VehicleBox box;
  world::DriverMemory memory;
};

/// Verdicts of both vehicle models on one plan (simulation.check_drivability; eval/tracking.h
/// counts how they agree).
struct PlanDrivability {
  bool checked = false;  // false: checking off, fewer than two states, or the plan unchanged
  planner::DrivabilityReport kinematic;  // eq. 17 per pair, kinematic bicycle
  planner::DrivabilityReport bullet;     // Bullet rollout along the whole plan
};

/// One planning cycle.
struct PlanRecord {
  double t = 0.0;
  planner::PlanResult result;
  PlanDrivability drivability;
};

struct CollisionRecord {
  double t = 0.0;              // [s]
  int vehicle_id = 0;          // track id of the oncoming vehicle
  Vec2 point;                  // [m]
  double ego_speed = 0.0;      // [m/s]
  double vehicle_speed = 0.0;  // [m/s]
};

/// The final state of one driver: its traits and frozen decision.
struct DriverOutcome {
  int id = 0;
  int lane = 0;
  double spawn_time = 0.0;
  world::DriverTraits traits;
  world::Decision actual = world::Decision::kNone;
  double actual_time = -1.0;
  bool interacted = false;  // the interaction guard held at some step
};

struct RunLog {
  Scenario scenario;
  std::string planner;
  RunStatus status = RunStatus::kError;
  std::string message;
  double end_time = 0.0;       // [s] simulated time at the end
  double travel_time = -1.0;   // [s] when the ego crossed the exit line D, -1 if it did not
  std::vector<EgoSample> ego;  // every physics step
  std::vector<VehicleSample> vehicles;  // every recording instant, active vehicles
  std::vector<double> record_times;     // [s] the recording instants
  std::vector<PlanRecord> plans;        // every planning cycle
  std::vector<CollisionRecord> collisions;
  std::vector<DriverOutcome> drivers;  // every vehicle that entered the road
};

}  // namespace turnlab::sim
