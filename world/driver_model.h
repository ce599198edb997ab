// The yield/preempt driver model of oncoming vehicles (docs/design.md, "World", the driver model of
// oncoming vehicles, after the paper's §4.2 and the decision tree of its ref. [19]).
//
// A driver sees only the ego's observed state, delayed by its reaction time, and from it
// perceives T_l, the time the ego needs to reach the crossing of the nominal left-turn path with
// the driver's lane. It decides with the physical cooperative acceleration ã_c (eq. 3 on the
// branch where it means "stay below this to let the ego go first") against its threshold H_i,
// then with the yield delay against δ_i, re-evaluating every step until it commits. It never
// reads a planner's plan, conflict point or arrival time.
#pragma once

#include <cstdint>
#include <deque>
#include <limits>
#include <string_view>

#include "common/fields.h"
#include "common/random.h"
#include "common/vec2.h"

namespace turnlab::world {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// Population parameters of the oncoming drivers. Per-driver traits are drawn from them.
struct DriverParams {
  // H_i ~ N(5.2, 2.8): the probit fit to GL's recorded permissive yields (docs/real-data.md,
  // `turnlab intent eval --fit-drivers`); the paper's §4.2 value, N(-0.15, 0.05) before
  // 2026-12-21, is what assets/studies/paper.yaml pins
  double threshold_h_mps2 = 5.2;         // mean of H_i [m/s^2]
  double threshold_h_sd_mps2 = 2.8;      // spread of H_i [m/s^2]
  double delay_threshold_s = 3.39;       // mean of delta_i [s] (paper §4.2)
  double delay_threshold_sd_s = 0.5;     // spread of delta_i [s]
  double reaction_time_min_s = 0.5;      // tau_r ~ U[min, max] [s]
  double reaction_time_max_s = 1.5;      // [s]
  double perception_error_sigma = 0.15;  // sigma of the lognormal factor on perceived times [-]
  double noncompliant_share = 0.0;       // share of drivers that never yield [-]
  double interaction_margin_s = 2.0;     // t_margin of the interaction guard [s]
  double safety_time_s = 1.0;            // t_safe added to the ego's clearing time [s]
  double yield_max_decel_mps2 = 3.0;     // b_yield,max of the delay branch [m/s^2]
  double commit_decel_mps2 = 3.0;        // b_comf: commitment when v^2 / (2 d_entry) exceeds it
  double hysteresis_accel_mps2 = 0.05;   // hysteresis on ã_c against H_i [m/s^2]
  double hysteresis_delay_s = 0.2;       // hysteresis on the delay against delta_i [s]
  double release_time_s = 2.0;           // t_release: give up yielding after T_l = inf this long
  double ego_max_speed_mps = 15.0;       // clamp of the ego's extrapolated speed [m/s]

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"threshold_h_mps2", "m/s^2", "mean cooperative-acceleration threshold H",
                Range::Closed(-5.0, 20.0)},
      threshold_h_mps2);
    v(FieldInfo{"threshold_h_sd_mps2", "m/s^2", "spread of H over drivers",
                Range::Closed(0.0, 5.0)},
      threshold_h_sd_mps2);
    v(FieldInfo{"delay_threshold_s", "s", "mean yield-delay threshold", Range::Closed(0.0, 30.0)},
      delay_threshold_s);
    v(FieldInfo{"delay_threshold_sd_s", "s", "spread of the delay threshold",
                Range::Closed(0.0, 10.0)},
      delay_threshold_sd_s);
    v(FieldInfo{"reaction_time_min_s", "s", "shortest reaction time", Range::Closed(0.0, 3.0)},
      reaction_time_min_s);
    v(FieldInfo{"reaction_time_max_s", "s", "longest reaction time", Range::Closed(0.0, 3.0)},
      reaction_time_max_s);
    v(FieldInfo{"perception_error_sigma", "", "lognormal sigma of the perceived-time error",
                Range::Closed(0.0, 2.0)},
      perception_error_sigma);
    v(FieldInfo{"noncompliant_share", "", "share of drivers that never yield",
                Range::Probability()},
      noncompliant_share);
    v(FieldInfo{"interaction_margin_s", "s", "t_margin of the interaction guard",
                Range::Closed(0.0, 10.0)},
      interaction_margin_s);
    v(FieldInfo{"safety_time_s", "s", "t_safe after the ego has cleared", Range::Closed(0.0, 10.0)},
      safety_time_s);
    v(FieldInfo{"yield_max_decel_mps2", "m/s^2", "largest deceleration the delay rule accepts",
                Range{0.0, 15.0, true, false}},
      yield_max_decel_mps2);
    v(FieldInfo{"commit_decel_mps2", "m/s^2", "commitment deceleration b_comf",
                Range{0.0, 15.0, true, false}},
      commit_decel_mps2);
    v(FieldInfo{"hysteresis_accel_mps2", "m/s^2", "hysteresis on a_c", Range::Closed(0.0, 5.0)},
      hysteresis_accel_mps2);
    v(FieldInfo{"hysteresis_delay_s", "s", "hysteresis on the delay", Range::Closed(0.0, 10.0)},
      hysteresis_delay_s);
    v(FieldInfo{"release_time_s", "s", "give up yielding after the ego stood this long",
                Range::Closed(0.0, 30.0)},
      release_time_s);
    v(FieldInfo{"ego_max_speed_mps", "m/s", "clamp of the ego's extrapolated speed",
                Range{0.0, 40.0, true, false}},
      ego_max_speed_mps);
  }
};

/// One driver's own traits, drawn once from DriverParams.
struct DriverTraits {
  double threshold_h = -0.15;      // H_i [m/s^2]
  double delay_threshold = 3.39;   // delta_i [s]
  double reaction_time = 1.0;      // tau_r [s]
  double perception_factor = 1.0;  // multiplies every perceived time [-]
  bool noncompliant = false;       // never yields
};

/// Draws a driver's traits (H_i and delta_i normal, tau_r uniform, perception factor lognormal).
DriverTraits DrawDriverTraits(const DriverParams& p, RandomStream& rng);

enum class Decision : std::uint8_t { kNone, kYield, kPreempt };
std::string_view ToString(Decision d);

/// The ego as the drivers observe it (true state, without delay; the delay is applied by
/// reading the history at t - tau_r).
struct EgoObservation {
  double t = 0.0;       // [s]
  Vec2 position;        // [m] rear-axle reference point
  double yaw = 0.0;     // [rad]
  double speed = 0.0;   // [m/s]
  double accel = 0.0;   // [m/s^2]
  double path_s = 0.0;  // [m] station of the ego's projection on the nominal left-turn path
};

/// Recent ego observations, for delayed perception.
class EgoHistory {
 public:
  explicit EgoHistory(double keep_s = 4.0) : keep_s_(keep_s) {}
  void Push(const EgoObservation& o);
  /// The latest observation taken at or before time t (the oldest one if none is).
  const EgoObservation& At(double t) const;
  bool empty() const { return obs_.empty(); }
  const EgoObservation& latest() const { return obs_.back(); }

 private:
  double keep_s_;
  std::deque<EgoObservation> obs_;
};

/// Time [s] to travel `distance` [m] starting at speed v [m/s] with constant acceleration a
/// [m/s^2], speed clamped to [0, v_max]; 0 for distance <= 0; infinity when the motion stops
/// short of the distance.
double TimeToTravel(double distance, double v, double a, double v_max);

/// The physical cooperative acceleration ã_c (docs/design.md, "World"): eq. 3, a_c = 2(d - v T) /
/// T^2, while v T <= 2d, else -v^2 / (2d) (the vehicle must stop short). T = infinity gives -v^2 /
/// (2d). d > 0 [m], v >= 0 [m/s].
double PhysicalCooperativeAccel(double d, double v, double t);

}  // namespace turnlab::world
