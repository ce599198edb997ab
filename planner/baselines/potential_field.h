// The potential-field (PF) baseline (docs/design.md, "Baselines"; docs/potential-field.md): speed
// control along the fixed nominal left-turn path, used predictively (Rasekhipour et al. 2017)
// with elliptical fields after Wolf & Burdick 2008 and Ji et al. 2017.
//
// Each oncoming vehicle i, predicted at constant velocity from its observed state, emits
//   U_i(x, t) = A exp(-xi^2 / (2 sigma_xi^2) - eta^2 / (2 sigma_eta^2)),
// (xi, eta) = x - p_i(t) in its body frame (xi forward, eta to its left; p_i = footprint centre);
// sigma_xi = sigma_0 + k_v v_i ahead of it (xi > 0), sigma_0 behind it;
// sigma_eta = (w_i + w_ego) / 2 + m.
// Each cycle the planner rolls out every constant jerk j of the grid {jerk_min, jerk_min + 0.25,
// ..., jerk_max} from the ego's (s, v, a) over a 3 s horizon at 0.1 s steps (acceleration held
// within [a_min, a_max], speed within [0, v_max]) and picks the admissible one minimising
//   J(j) = sum_k [ sum_i U_i(x(s_k), t_k) + w_v (v_k - v_des(s_k))^2 ] + w_j j^2,
// where U_i(x(s_k), t_k) is the largest field over the ego footprint's centre and four corners
// with its reference point at station s_k of the nominal path, and v_des(s) = min(desired
// speed, the curvature speed envelope).
// Admissible: v^2 |kappa| <= a_lat_max at every step, and the end speed can still brake at the
// comfortable deceleration to the curvature ahead; the hold rule of ICMP: before the hold point a
// jerk either keeps the ego able to stop short of the hold point (strongest braking from the end
// state), or passes it without stopping in a lane (speed >= v_c_min or still accelerating until
// the ego has cleared the last lane); once past the hold point only the latter. The chosen jerk
// is followed by the time-optimal profile (FastestAlongPath) to the exit (GO) or to a stop at the
// hold point (YIELD). Before the ego's footprint enters the first conflict zone, a GO plan is
// checked by eq. 18 (MinTtcAlong on constant-velocity predictions): a TTC below ttc_min_s is an
// emergency stop at the hold point.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "common/fields.h"
#include "common/trajectory.h"
#include "planner/planner.h"
#include "planner/speed_limits.h"
#include "planner/station_tracker.h"
#include "vehicles/vehicle_params.h"
#include "world/intersection.h"

namespace turnlab::planner {

struct PotentialFieldOptions {
  // the field (tuned once on assets/scenarios/tuning/, docs/potential-field.md)
  double amplitude = 8.0;  // A [-] peak of one vehicle's field
  double sigma0_m = 6.0;   // sigma_0 [m] longitudinal spread behind a vehicle (and ahead at rest)
  double k_v_s = 0.6;      // k_v [s] growth of the spread ahead of a vehicle with its speed
  double margin_m = 0.5;   // m [m] added to the half widths in sigma_eta
  // the cost
  double w_v = 0.02;                // w_v [1/(m/s)^2] weight of the speed error per step
  double w_j = 0.05;                // w_j [1/(m/s^3)^2] weight of the squared jerk
  double desired_speed_mps = 10.0;  // v_des [m/s] before the curvature envelope
  // the search
  double horizon_s = 3.0;        // [s] rollout horizon
  double step_s = 0.1;           // [s] rollout step t_k
  double jerk_step_mps3 = 0.25;  // [m/s^3] spacing of the jerk grid
  // limits and hold rules, as ICMP
  SpeedLimits limits;               // speed, acceleration, jerk and lateral limits
  double comfort_decel_mps2 = 2.0;  // [m/s^2] braking of the speed envelope and of the stop plan
  double hold_margin_m = 0.5;       // [m] hold short of the first conflict zone by
  double commit_tolerance_m = 0.4;  // [m] past the hold point by more than this: committed
  double v_c_min_mps = 2.0;         // [m/s] never crawl through a lane
  double ttc_min_s = 1.5;           // [s] TTC_min of eq. 18
  double ttc_horizon_s = 5.0;       // [s] TTC look-ahead
  double ttc_inflate_m = 0.2;       // [m] box inflation of the TTC check
  double plan_length_s = 10.0;      // [s] least length of the returned trajectory
  double replan_error_m = 0.5;      // [m] a_0 from the previous plan while the error is below
  double mattered_share = 0.05;     // a field peak above this share of A makes a vehicle a
                                    // candidate of the plan log

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"amplitude", "", "peak A of a vehicle's field", Range{0.0, 1000.0, true, false}},
      amplitude);
    v(FieldInfo{"sigma0_m", "m", "longitudinal spread sigma_0 behind a vehicle",
                Range{0.0, 100.0, true, false}},
      sigma0_m);
    v(FieldInfo{"k_v_s", "s", "growth k_v of the spread ahead of a vehicle with its speed",
                Range::Closed(0.0, 10.0)},
      k_v_s);
    v(FieldInfo{"margin_m", "m", "margin m added to the half widths in sigma_eta",
                Range::Closed(0.0, 5.0)},
      margin_m);
    v(FieldInfo{"w_v", "1/(m/s)^2", "weight of the squared speed error per step",
                Range::Closed(0.0, 1000.0)},
      w_v);
    v(FieldInfo{"w_j", "1/(m/s^3)^2", "weight of the squared jerk", Range::Closed(0.0, 1000.0)},
      w_j);
    v(FieldInfo{"desired_speed_mps", "m/s", "desired speed v_des", Range{0.0, 30.0, true, false}},
      desired_speed_mps);
    v(FieldInfo{"horizon_s", "s", "rollout horizon", Range::Closed(0.5, 10.0)}, horizon_s);
    v(FieldInfo{"step_s", "s", "rollout step", Range::Closed(0.01, 0.5)}, step_s);
    v(FieldInfo{"jerk_step_mps3", "m/s^3", "spacing of the jerk grid", Range::Closed(0.01, 4.0)},
      jerk_step_mps3);
    v.Section("limits", "speed, acceleration, jerk and lateral limits (as ICMP)", limits);
    v(FieldInfo{"comfort_decel_mps2", "m/s^2", "braking of the speed envelope and the stop plan",
                Range{0.0, 10.0, true, false}},
      comfort_decel_mps2);
    v(FieldInfo{"hold_margin_m", "m", "hold short of the first conflict zone by",
                Range::Closed(0.0, 10.0)},
      hold_margin_m);
    v(FieldInfo{"commit_tolerance_m", "m", "past the hold point by more than this: committed",
                Range::Closed(0.0, 10.0)},
      commit_tolerance_m);
    v(FieldInfo{"v_c_min_mps", "m/s", "least speed inside a lane (unless accelerating)",
                Range{0.0, 10.0, true, false}},
      v_c_min_mps);
    v(FieldInfo{"ttc_min_s", "s", "least time to collision (eq. 18)", Range::Closed(0.0, 10.0)},
      ttc_min_s);
    v(FieldInfo{"ttc_horizon_s", "s", "TTC look-ahead", Range{0.0, 20.0, true, false}},
      ttc_horizon_s);
    v(FieldInfo{"ttc_inflate_m", "m", "box inflation of the TTC check", Range::Closed(0.0, 5.0)},
      ttc_inflate_m);
    v(FieldInfo{"plan_length_s", "s", "least length of the planned trajectory",
                Range::Closed(1.0, 60.0)},
      plan_length_s);
    v(FieldInfo{"replan_error_m", "m", "use the previous plan's acceleration below this error",
                Range::Closed(0.0, 10.0)},
      replan_error_m);
    v(FieldInfo{"mattered_share", "", "field peak share of A that logs a vehicle as candidate",
                Range::Probability()},
      mattered_share);
  }
  /// Field errors, and the bound on a cycle's cost: the rollouts of every jerk of the grid over
  /// the horizon, (horizon_s / step_s) x ((jerk_max - jerk_min) / jerk_step_mps3 + 1) steps.
  std::vector<std::string> Validate() const;
  /// Rollout steps of one cycle (each evaluates the field of every oncoming vehicle).
  double RolloutSteps() const;
  static constexpr double kMaxRolloutSteps = 20000;  // 20 x the default's 990
};

/// Field U_i [-] of one oncoming vehicle at world point `x` [m], the vehicle's footprint centre
/// at `center` [m] heading `yaw` [rad] at `speed` [m/s] (negative speeds count as 0), of width
/// `width` [m]; the ego's width `ego_width` [m] enters sigma_eta. See the header comment.
double VehicleField(const PotentialFieldOptions& options, const Vec2& x, const Vec2& center,
                    double yaw, double speed, double width, double ego_width);

/// One constant-jerk rollout along the path from (s0, v0, a0): samples k = 0..N at t_k = k step
/// (relative time), accelerations held in [a_min, a_max] and speeds in [0, v_max] of `limits`.
/// `jerk` is the commanded jerk; a sample's jerk is the one actually applied over the step before
/// it (0 once the acceleration saturates or the car stands).
std::vector<MotionSample> ConstantJerkRollout(double s0, double v0, double a0, double jerk,
                                              const SpeedLimits& limits, double horizon,
                                              double step);

class PotentialFieldPlanner final : public Planner {
 public:
  /// Throws std::invalid_argument for invalid options (the message names the field).
  PotentialFieldPlanner(const world::Intersection& intersection,
                        const vehicles::VehicleParams& vehicle,
                        const PotentialFieldOptions& options);
  std::string_view name() const override { return "pf"; }

  /// One cycle. decision kGo when the ego is committed or the chosen jerk takes it past the
  /// hold point within the horizon. candidates: one record per vehicle whose field peak on the
  /// chosen or the field-free plan exceeds mattered_share A (feasible = the ego is predicted to
  /// pass first; t_e = when the ego enters the vehicle's lane [s from t_0], t_f = when the
  /// vehicle's rear clears its conflict zone at constant velocity [s from t_0]; reason says
  /// which peak). predicted_preempt: those predicted to clear their zone before the ego enters
  /// their lane.
  PlanResult Plan(const PlanningSnapshot& snapshot) override;

  /// The jerk [m/s^3] chosen in the last cycle (nullopt when the cycle fell back to the
  /// time-optimal stop or go profile because no jerk of the grid was admissible).
  std::optional<double> last_jerk() const { return last_jerk_; }
  /// The jerk grid {jerk_min, jerk_min + step, ...} up to jerk_max [m/s^3].
  std::vector<double> JerkGrid() const;

 private:
  const world::Intersection& intersection_;
  vehicles::VehicleParams vehicle_;
  PotentialFieldOptions options_;
  std::vector<double> envelope_s_;  // [m] stations of the speed envelope (nominal path)
  std::vector<double> envelope_v_;  // [m/s] curvature speed, braked back at comfort_decel
  StationTracker station_;          // the ego station, cycle after cycle
  bool committed_ = false;          // past the hold point: never stop in a lane
  bool last_go_ = false;            // the last decision was GO
  Trajectory last_plan_;
  std::optional<double> last_jerk_;

  double Envelope(double s) const;
};

}  // namespace turnlab::planner
