// A scenario: everything one run needs, as loaded and validated from a YAML file
// (docs/scenario-format.md). It aggregates the parameter structs of every module, which is
// why it lives in sim/ rather than world/.
#pragma once

#include <string>
#include <vector>

#include "common/fields.h"
#include "planner/baselines/gap_acceptance.h"
#include "planner/baselines/potential_field.h"
#include "planner/icmp/icmp_planner.h"
#include "planner/signal_gate.h"
#include "vehicles/vehicle_params.h"
#include "world/intersection.h"
#include "world/signal.h"
#include "world/traffic.h"

namespace turnlab::sim {

struct EgoSpec {
  double distance_to_stop_line_m = 25.0;  // [m] front bumper before the stop line at t = 0
  double speed_mps = 8.0;                 // [m/s] initial speed
  vehicles::VehicleParams vehicle;
  vehicles::ControllerParams controller;

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"distance_to_stop_line_m", "m", "front bumper before the stop line at t = 0",
                Range::Closed(0.0, 140.0)},
      distance_to_stop_line_m);
    v(FieldInfo{"speed_mps", "m/s", "initial speed", Range::Closed(0.0, 20.0)}, speed_mps);
    v.Section("vehicle", "the ego car (Bullet raycast vehicle and bicycle model)", vehicle);
    v.Section("controller", "trajectory-tracking controller", controller);
  }
};

struct PlannerSpec {
  std::string name = "icmp";  // which planner runs the ego (sim/planner_registry.h)
  planner::IcmpOptions icmp;
  planner::GapAcceptanceOptions gap;
  planner::PotentialFieldOptions pf;
  planner::SignalGateOptions signal;

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"name",
                "",
                "planner that drives the ego",
                Range::Any(),
                {"icmp", "pf", "gap", "plugin"}},
      name);
    v.Section("icmp", "intended cooperative motion planner (paper section 3)", icmp);
    v.Section("gap", "gap-acceptance baseline", gap);
    v.Section("pf", "potential-field baseline (docs/potential-field.md)", pf);
    v.Section("signal", "every planner at a signal (planner/signal_gate.h)", signal);
  }
};

struct SimulationSpec {
  double physics_dt_s = 0.01;  // [s] fixed physics step (100 Hz)
  double planning_dt_s = 0.1;  // [s] planning period (10 Hz)
  double record_dt_s = 0.1;    // [s] tracks.csv period (10 Hz)
  // check every new plan with both vehicle models of planner/drivability.h (kinematic bicycle,
  // Bullet rollout) under planner.icmp.drivability's thresholds and record both verdicts
  // (docs/tracking.md); off by default: the Bullet rollout of every plan makes the default run
  // ~50x slower (bench/sim_bench: 11x real time instead of 560x)
  bool check_drivability = false;
  // after the ego crosses the exit line D the run may go on for run_out_m along the exit lane,
  // the planner's task done: the ego follows the fastest profile under the run-out limits
  // (travel_time_far_s of eval/metrics.h needs 50 m); 0 ends the run at D
  double run_out_m = 0.0;           // [m] past D
  double run_out_speed_mps = 13.9;  // [m/s] speed limit of the run-out
  double run_out_accel_mps2 = 1.5;  // [m/s^2] acceleration of the run-out

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"physics_dt_s", "s", "fixed physics step", Range::Closed(0.001, 0.02)},
      physics_dt_s);
    v(FieldInfo{"planning_dt_s", "s", "planning period", Range::Closed(0.02, 1.0)}, planning_dt_s);
    v(FieldInfo{"record_dt_s", "s", "recording period of tracks.csv", Range::Closed(0.01, 1.0)},
      record_dt_s);
    v(FieldInfo{"check_drivability", "",
                "check every new plan with both vehicle models (kinematic, Bullet rollout)"},
      check_drivability);
    v(FieldInfo{"run_out_m", "m",
                "drive on this far past the exit line D before the run ends (0: end at D)",
                Range::Closed(0.0, 190.0)},
      run_out_m);
    v(FieldInfo{"run_out_speed_mps", "m/s", "speed limit after D", Range::Closed(1.0, 30.0)},
      run_out_speed_mps);
    v(FieldInfo{"run_out_accel_mps2", "m/s^2", "acceleration after D", Range::Closed(0.1, 5.0)},
      run_out_accel_mps2);
  }
};

struct Scenario {
  std::string name = "unnamed";
  std::string source;  // file it was loaded from ("<embedded>" for built-in text)
  int seed = 1;
  double duration_s = 60.0;  // [s] simulated time before a timeout
  world::IntersectionParams intersection;
  world::TrafficParams traffic;
  world::SignalPlan signal;
  EgoSpec ego;
  PlannerSpec planner;
  SimulationSpec simulation;

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"name", "", "scenario name, used in outputs"}, name);
    v(FieldInfo{"seed", "", "seed of every random stream of the run", Range::Closed(0, 2147483647)},
      seed);
    v(FieldInfo{"duration_s", "s", "simulated time before the run times out",
                Range::Closed(1.0, 3600.0)},
      duration_s);
    v.Section("intersection", "geometry of the intersection", intersection);
    v.Section("traffic", "oncoming traffic", traffic);
    v.Section("signal", "fixed-time two-phase signal (off by default)", signal);
    v.Section("ego", "the ego vehicle and its start", ego);
    v.Section("planner", "the left-turn planner", planner);
    v.Section("simulation", "time steps", simulation);
  }

  /// All validation messages (fields and cross-field rules), prefixed with their field paths.
  std::vector<std::string> Validate() const;
};

}  // namespace turnlab::sim
