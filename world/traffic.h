// Oncoming traffic: flow generation (seeded shifted-exponential headways, or vehicles listed
// explicitly), car following with the IDM, and the yield/preempt driver model of
// driver_model.h. The ego enters only as observations; the traffic never reads a plan.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/fields.h"
#include "common/random.h"
#include "common/vehicle_state.h"
#include "world/driver_model.h"
#include "world/idm.h"
#include "world/intersection.h"
#include "world/signal.h"

namespace turnlab::world {

/// A vehicle given explicitly in a scenario, with its initial state. Traits left at NaN (or
/// noncompliant at -1) are drawn from the driver population like those of flow vehicles.
struct ExplicitVehicle {
  int lane = 0;
  double distance_to_stop_line_m = 50.0;  // [m] front bumper before the stop line (< 0: past)
  double speed_mps = 13.9;                // [m/s] initial speed
  double desired_speed_mps = 13.9;        // [m/s] IDM v0 of this driver
  double length_m = 4.7;                  // [m]
  double width_m = 1.85;                  // [m]
  double threshold_h_mps2 = kNaN;         // H_i [m/s^2]
  double delay_threshold_s = kNaN;        // delta_i [s]
  double reaction_time_s = kNaN;          // tau_r [s]
  int noncompliant = -1;                  // 1 never yields, 0 compliant, -1 drawn

  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"lane", "", "oncoming lane (0 = next to the median)", Range::Closed(0, 5)}, lane);
    v(FieldInfo{"distance_to_stop_line_m", "m", "front bumper before the stop line",
                Range::Closed(-50.0, 1000.0)},
      distance_to_stop_line_m);
    v(FieldInfo{"speed_mps", "m/s", "initial speed", Range::Closed(0.0, 40.0)}, speed_mps);
    v(FieldInfo{"desired_speed_mps", "m/s", "IDM desired speed", Range{0.0, 40.0, true}},
      desired_speed_mps);
    v(FieldInfo{"length_m", "m", "vehicle length", Range::Closed(2.0, 20.0)}, length_m);
    v(FieldInfo{"width_m", "m", "vehicle width", Range::Closed(1.0, 3.0)}, width_m);
    v(FieldInfo{"threshold_h_mps2", "m/s^2", "own threshold H (omit to draw)",
                Range::Closed(-5.0, 20.0)},
      threshold_h_mps2);
    v(FieldInfo{"delay_threshold_s", "s", "own delay threshold (omit to draw)",
                Range::Closed(0.0, 30.0)},
      delay_threshold_s);
    v(FieldInfo{"reaction_time_s", "s", "own reaction time (omit to draw)",
                Range::Closed(0.0, 3.0)},
      reaction_time_s);
    v(FieldInfo{"noncompliant", "", "1 never yields, 0 compliant, -1 drawn", Range::Closed(-1, 1)},
      noncompliant);
  }
};

/// A driver's answer to the signal (docs/design.md, "Signals").
enum class SignalIntent : std::uint8_t {
  kNone,  // green, or no signal
  kStop,  // stops at the stop line (red, or a yellow it can stop for comfortably)
  kGo,    // a yellow it cannot stop for comfortably: drives on, kept until the next green
};

/// The signal rules of the oncoming drivers (docs/design.md, "Signals").
struct SignalDriving {
  double startup_delay_s = 1.0;     // [s] a standing driver starts this long after it may
  double startup_accel_mps2 = 0.1;  // [m/s^2] IDM acceleration that counts as "may start"

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"startup_delay_s", "s",
                "a standing driver starts this long after it may (signal on only)",
                Range::Closed(0.0, 5.0)},
      startup_delay_s);
    v(FieldInfo{"startup_accel_mps2", "m/s^2",
                "IDM acceleration of a standing driver that counts as a reason to start",
                Range::Closed(0.0, 2.0)},
      startup_accel_mps2);
  }
};

struct TrafficParams {
  double flow_rate_vph = 900.0;           // [veh/h] total oncoming flow over all crossed lanes
  double min_headway_s = 1.2;             // [s] shift of the shifted-exponential headways
  double desired_speed_sd_mps = 1.0;      // [m/s] spread of desired speeds around the IDM v0
  double length_mean_m = 4.7;             // [m]
  double length_sd_m = 0.3;               // [m]
  double width_mean_m = 1.85;             // [m]
  double width_sd_m = 0.08;               // [m]
  std::vector<double> lane_shares;        // per crossed lane, summing to 1 (empty: equal)
  std::vector<ExplicitVehicle> vehicles;  // listed vehicles; with them, flows start at t = 0
  IdmParams idm;
  DriverParams driver;
  SignalDriving signal;

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"flow_rate_vph", "veh/h", "total oncoming flow (0: only listed vehicles)",
                Range::Closed(0.0, 3600.0)},
      flow_rate_vph);
    v(FieldInfo{"min_headway_s", "s", "shift of the exponential headways",
                Range{0.0, 10.0, true, false}},
      min_headway_s);
    v(FieldInfo{"desired_speed_sd_mps", "m/s", "spread of desired speeds",
                Range::Closed(0.0, 10.0)},
      desired_speed_sd_mps);
    v(FieldInfo{"length_mean_m", "m", "mean vehicle length", Range::Closed(2.0, 20.0)},
      length_mean_m);
    v(FieldInfo{"length_sd_m", "m", "spread of vehicle lengths", Range::Closed(0.0, 5.0)},
      length_sd_m);
    v(FieldInfo{"width_mean_m", "m", "mean vehicle width", Range::Closed(1.0, 3.0)}, width_mean_m);
    v(FieldInfo{"width_sd_m", "m", "spread of vehicle widths", Range::Closed(0.0, 1.0)},
      width_sd_m);
    v.Section("idm", "car-following model of the oncoming vehicles", idm);
    v.Section("driver", "yield/preempt driver model", driver);
    v.Section("signal", "how the drivers answer the signal (when the scenario has one)", signal);
  }
  /// Field messages plus the cross-field rules (shares, mean headway above its shift, lanes).
  std::vector<std::string> Validate(int crossed_lanes) const;
};

/// What a driver has decided, and why, at the current step.
struct DriverMemory {
  Decision decision = Decision::kNone;  // current intention
  bool interacting = false;             // the interaction guard holds
  bool committed = false;               // past the point of comfortable stopping
  Decision actual = Decision::kNone;    // frozen decision (at commitment or release)
  double actual_time = -1.0;            // [s] when it froze
  double a_c = kInfinity;               // [m/s^2] physical cooperative acceleration ã_c
  double t_l = kInfinity;               // [s] perceived T_l
  double t_clear_ego = kInfinity;       // [s] perceived time until the ego has left the lane
  double infinite_since = -1.0;         // [s] start of T_l = inf, or -1
  bool released = false;                // gave up yielding to a standing ego
  bool braking_for_ego = false;         // the ego's footprint is in its lane ahead
};

struct OncomingVehicle {
  int id = 0;  // track id, 1.. (0 is the ego)
  int lane = 0;
  double s = 0.0;      // [m] front-bumper station along the lane
  double speed = 0.0;  // [m/s]
  double accel = 0.0;  // [m/s^2]
  VehicleBox box;
  double desired_speed = 13.9;  // [m/s]
  double spawn_time = 0.0;      // [s] when it enters (or entered) the lane
  bool active = false;          // on the road now
  bool exited = false;          // left the simulated lane
  DriverTraits traits;
  DriverMemory memory;
  SignalIntent signal_intent = SignalIntent::kNone;  // its answer to the signal
  double start_at = -1.0;  // [s] when a standing driver starts (-1: not waiting to start)
};

/// The current ego, as the traffic sees it this step: footprint for "brake for a car in the
/// lane" (no decision delay) and its velocity.
struct EgoNow {
  std::vector<Vec2> footprint;  // corners
  Vec2 velocity;                // [m/s]
};

class Traffic {
 public:
  /// Draws the whole oncoming population for `duration` [s] of simulation from `rng`
  /// (independent forks per lane for headways and per vehicle for traits). With a `signal`
  /// and no listed vehicle, the prefilled road is run alone for one cycle before t = 0
  /// (steps of `warm_up_dt` [s]), so that the queues of the signal are there at t = 0.
  Traffic(const Intersection& intersection, const TrafficParams& params, const RandomStream& rng,
          double duration, const SignalPlan& signal = {}, double warm_up_dt = 0.01);

  /// Advances every vehicle by dt [s] from time t: spawns arrivals, perceives the ego from
  /// `history` (delayed per driver), decides, and integrates the IDM / yield accelerations.
  void Step(double t, double dt, const EgoHistory& history, const EgoNow& ego);

  /// Every vehicle of the population, in id order (check `active`).
  const std::vector<OncomingVehicle>& vehicles() const { return vehicles_; }
  /// World state of a vehicle (position = footprint centre).
  VehicleState StateOf(const OncomingVehicle& v, double t) const;
  const Intersection& intersection() const { return intersection_; }

 private:
  void Decide(OncomingVehicle& v, double t, const EgoHistory& history) const;
  // The driver's answer to the signal's `state` (the yellow decision taken once, then kept).
  void AnswerSignal(OncomingVehicle& v, const SignalState& state) const;
  // The start-up delay of a standing driver: holds `accel` at 0 until start_at.
  double StartUp(OncomingVehicle& v, double t, double accel) const;
  // Runs the road alone from `from` [s] to 0 and drops the vehicles that left it.
  void WarmUp(double from, double dt);
  // The IDM acceleration of v with its yield motion, and whether it brakes for the ego's
  // footprint in its lane.
  struct Acceleration {
    double accel = 0.0;  // [m/s^2]
    bool braking_for_ego = false;
  };
  Acceleration Accelerate(const OncomingVehicle& v, const OncomingVehicle* leader,
                          const EgoNow& ego) const;

  const Intersection& intersection_;
  TrafficParams params_;
  SignalPlan signal_;
  std::vector<OncomingVehicle> vehicles_;
  std::vector<std::vector<int>> lane_order_;  // per lane, indices into vehicles_ front to back
  std::vector<double> accel_scratch_;
};

}  // namespace turnlab::world
