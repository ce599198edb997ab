// Speed planning of the ICMP planner (paper §3.5.2, eqs. 14–16; docs/design.md, "ICMP planner"
// step 6). Time t [s] counts from the planning instant; station s [m] along the planned path;
// speed s' [m/s], acceleration s'' [m/s^2], jerk s''' [m/s^3].
//
// The approach profile is the quintic s(t) = sum_i a_i t^i (eq. 15, the minimum-jerk family of
// eq. 14) with s(0) = 0, s'(0) = v_0, s''(0) = a_0 (eqs. 16.b–d), s(T_e) = L_p (16.e), s''(T_e) = 0
// and s'(T_e) = v_end in [v_c,min, v_c,max]. For fixed (T_e, v_end) the six conditions fix the
// coefficients in closed form (FitQuintic), so the problem has two true unknowns. Bounds
// (16.f–h plus lateral acceleration): 0 <= s' <= v_max, a_min <= s'' <= a_max,
// jerk_min <= s''' <= jerk_max, checked at the analytic extrema (roots of the next derivative),
// and s'^2 |kappa(s)| <= a_lat,max on a grid of at most 0.05 s (16.i: T_lo <= T_e <= T_hi); the
// lateral check bounds each grid interval by (peak speed on it)^2 x (largest |kappa| over the
// stations it covers), so no violation hides between grid points.
// Objective (16.a, squared reading, docs/design.md, ICMP step 6): alpha W_1(int_0^T_e s'''^2 dt) +
// (1 - alpha) W_2(T_e), W_i min-max normalisations whose ranges the caller pools over the
// conflict points of a candidate (PoolNormalisation).
//
// SolveSpeed: a bracketing pass over a (T_e, v_end) grid (for each T_e the jerk-optimal v_end in
// closed form plus the window ends), candidates checked in order of cost until one is feasible;
// then a golden-section search in T_e between the grid neighbours along v_end = v*(T_e), and
// NLopt COBYLA polishing (T_e, delta), v_end = v*(T_e) + delta, under the bounds with the
// constraint "largest normalised violation <= 0", run only when a constraint is active at the
// 1-D optimum (otherwise v*(T_e) is the best v_end for every T_e and the 1-D optimum is the
// optimum), e.g. alpha = 0. Every improvement is re-checked and kept only if feasible and cheaper.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "common/fields.h"
#include "common/path.h"
#include "common/trajectory.h"
#include "planner/speed_limits.h"

namespace turnlab::planner {

/// How W_1 and W_2 of eq. 16.a are normalised: on fixed ranges, the same in every cycle
/// (FixedNormalisation), or min-max over each candidate's feasible grid (PoolNormalisation, the
/// earlier reading, whose optimum drifts far above the fastest feasible time as the jerk
/// integral falls like T^-5).
enum class NormalisationMode { kFixed, kPooled };

struct SpeedOptions {
  double alpha = 0.5;  // [-] weight of the jerk term (16.a)
  NormalisationMode normalisation = NormalisationMode::kFixed;
  // W_1 = int j^2 dt / this: the largest jerk integral within the bounds, jerk_max^2 T_max
  double jerk_range_m2ps5 = 240.0;  // [m^2/s^5] (4 m/s^3)^2 x 15 s
  double time_range_s = 15.0;       // [s] W_2 = T_e / this: T_max
  int time_grid = 16;               // [-] T_e samples of the bracketing pass
  int speed_grid = 4;        // [-] extra v_end samples per T_e (besides the optimum and the ends)
  bool polish = true;        // [-] NLopt COBYLA polishing after the grid and golden section
  int max_evaluations = 12;  // [-] NLopt evaluation budget
  double active_margin = 0.02;  // [-] normalised slack below which a constraint counts as active
  SpeedLimits limits;

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"alpha", "", "weight of the jerk term against time", Range::Probability()}, alpha);
    VisitChoice(v,
                FieldInfo{"normalisation",
                          "",
                          "W_1, W_2 on fixed ranges or min-max over each candidate's grid",
                          Range::Any(),
                          {"fixed", "pooled"}},
                normalisation);
    v(FieldInfo{"jerk_range_m2ps5", "m^2/s^5", "jerk-integral range of the fixed normalisation",
                Range{0.0, 1e4, true, false}},
      jerk_range_m2ps5);
    v(FieldInfo{"time_range_s", "s", "time range of the fixed normalisation",
                Range{0.0, 60.0, true, false}},
      time_range_s);
    v(FieldInfo{"time_grid", "", "T_e samples of the bracketing pass", Range::Closed(2, 200)},
      time_grid);
    v(FieldInfo{"speed_grid", "", "extra v_end samples per T_e", Range::Closed(0, 100)},
      speed_grid);
    v(FieldInfo{"polish", "", "polish the 1-D optimum with NLopt COBYLA"}, polish);
    v(FieldInfo{"max_evaluations", "", "NLopt evaluation budget", Range::Closed(1, 10000)},
      max_evaluations);
    v(FieldInfo{"active_margin", "", "normalised slack below which a constraint is active",
                Range::Closed(0.0, 1.0)},
      active_margin);
    v.Section("limits", "speed, acceleration, jerk and lateral bounds", limits);
  }
  /// Field errors, and the bound on a candidate's cost: time_grid x (speed_grid + 1) profiles.
  std::vector<std::string> Validate() const {
    std::vector<std::string> errors = ValidateFields(*this);
    const double profiles = static_cast<double>(time_grid) * (speed_grid + 1);
    if (errors.empty() && profiles > kMaxProfiles) {
      errors.push_back("speed_grid = " + std::to_string(speed_grid) +
                       ": time_grid x (speed_grid + 1) = " + std::to_string(time_grid) + " x " +
                       std::to_string(speed_grid + 1) + " profiles per conflict point; expected " +
                       "at most " + std::to_string(static_cast<int>(kMaxProfiles)) +
                       ", as a cycle's time grows with them");
    }
    return errors;
  }
  static constexpr double kMaxProfiles = 2000;  // 33 x the default's 12 x 5
};

/// |kappa| along a path as knots (s_i, |kappa_i|), s_i increasing from 0. Between knots the
/// bound used is max(|kappa_i|, |kappa_(i+1)|), an exact upper bound for piecewise-linear
/// curvature (common/path.h interpolates linearly). An empty table means a straight path.
struct CurvatureTable {
  std::vector<double> s;          // [m]
  std::vector<double> abs_kappa;  // [1/m]

  /// Knots at the path's own samples between stations s_begin and s_end (re-based to 0).
  static CurvatureTable FromPath(const Path& path, double s_begin, double s_end);
  /// Knots every ds on [0, length] from a curvature function kappa(s).
  static CurvatureTable FromFunction(const std::function<double(double)>& kappa, double length,
                                     double ds);
  /// Upper bound of |kappa| on the bin containing s (clamped to the table).
  double BoundAt(double s) const;
  /// Upper bound of |kappa| over the stations [s_a, s_b] (s_a <= s_b): the largest knot of every
  /// bin the interval touches.
  double BoundOver(double s_a, double s_b) const;
  /// Largest |kappa| of all knots (0 for an empty table).
  double Max() const;
};

/// The approach speed problem for one conflict point.
struct SpeedProblem {
  double v0 = 0.0;           // [m/s] s'(0)
  double a0 = 0.0;           // [m/s^2] s''(0)
  double length = 0.0;       // [m] L_p, s(T_e)
  double t_lo = 0.0;         // [s] max(T_f, T_kin,min)
  double t_hi = 0.0;         // [s] min(T_p(H + dH), T_max)
  double v_end_min = 2.0;    // [m/s] v_c,min
  double v_end_max = 0.0;    // [m/s] v_c,max = sqrt(a_lat,max / kappa(P_c)) (capped by the caller)
  CurvatureTable curvature;  // |kappa| along [0, length]
};

/// A quintic piece s(t) = sum_i a[i] t^i on [0, duration].
struct Quintic {
  std::array<double, 6> a{};  // [m/s^i]
  double duration = 0.0;      // [s]

  double Position(double t) const;
  double Speed(double t) const;
  double Accel(double t) const;
  double Jerk(double t) const;
};

/// The quintic with s(0) = 0, s'(0) = v0, s''(0) = a0, s(T) = length, s'(T) = v_end, s''(T) = 0.
/// Closed form: with e0 = L - v0 T - a0 T^2/2, e1 = v_end - v0 - a0 T, e2 = -a0,
/// a3 = (10 e0 - 4 e1 T + e2 T^2/2)/T^3, a4 = (-15 e0 + 7 e1 T - e2 T^2)/T^4,
/// a5 = (6 e0 - 3 e1 T + e2 T^2/2)/T^5. Precondition: T > 0.
Quintic FitQuintic(double v0, double a0, double length, double duration, double v_end);
/// int_0^T s'''(t)^2 dt in closed form.
double JerkIntegral(const Quintic& q);
/// The v_end minimising JerkIntegral for fixed (v0, a0, length, T) (J is quadratic in v_end).
double JerkOptimalEndSpeed(double v0, double a0, double length, double duration);

enum class SpeedConstraint {
  kNone,
  kInput,     // invalid problem or options
  kDuration,  // T_lo <= T_e <= T_hi
  kEndSpeed,  // v_c,min <= s'(T_e) <= v_c,max
  kBoundary,  // a boundary condition missed (numerical failure)
  kSpeedMin,  // s' >= 0
  kSpeedMax,  // s' <= v_max
  kAccelMin,
  kAccelMax,
  kJerkMin,
  kJerkMax,
  kLateral,      // s'^2 |kappa(s)| <= a_lat,max
  kStopDistance  // a stop cannot be made within the distance
};
const char* ToString(SpeedConstraint c);

/// Outcome of checking a profile against every constraint.
struct SpeedCheck {
  bool feasible = false;
  SpeedConstraint worst = SpeedConstraint::kNone;  // largest violation relative to its bound
  double violation = 0.0;     // amount of the worst violation, in that constraint's unit
  double time = 0.0;          // [s] where it occurs
  double score = 0.0;         // [-] largest violation divided by its bound's scale (<= 0 feasible)
  double bounds_score = 0.0;  // [-] the same over speed, accel, jerk and lateral bounds only
  std::string message;        // every violated constraint with amount and time
};

/// Checks `q` against the boundary conditions, the duration and end-speed windows of `p` and
/// every bound of `limits` (speed/accel/jerk at analytic extrema, lateral on the time grid).
/// `with_message` false skips building the message and, once a cheaper bound already fails, the
/// lateral grid (inner loops); `feasible` is exact either way.
SpeedCheck CheckQuintic(const Quintic& q, const SpeedProblem& p, const SpeedLimits& limits,
                        bool with_message = true);

/// Min-max normalisation ranges of the two cost terms (16.a); W(x) = (x - min)/(max - min), 0 when
/// max == min.
struct SpeedNormalisation {
  double jerk_min = 0.0, jerk_max = 0.0;  // [m^2/s^5]
  double time_min = 0.0, time_max = 0.0;  // [s]
};
/// Pools the ranges over the feasible points (T_e on the bracketing grid, v_end = clamp(v*(T_e)),
/// the jerk-optimal end speed in the window) of every problem (the conflict points of one
/// candidate); problems with no feasible grid point contribute nothing. All infeasible: all zero
/// ranges (every W is 0). Solutions may fall slightly outside the ranges (W is not clamped).
SpeedNormalisation PoolNormalisation(const std::vector<SpeedProblem>& problems,
                                     const SpeedOptions& options = {});
/// The fixed ranges: int j^2 on [0, options.jerk_range_m2ps5], T_e on [0, options.time_range_s].
SpeedNormalisation FixedNormalisation(const SpeedOptions& options);

/// options.normalisation's ranges for the problems of one candidate.
SpeedNormalisation Normalisation(const std::vector<SpeedProblem>& problems,
                                 const SpeedOptions& options);

/// alpha W_1(jerk_integral) + (1 - alpha) W_2(duration).
double SpeedCost(double jerk_integral, double duration, const SpeedNormalisation& n, double alpha);

enum class SpeedStatus { kOk, kInfeasible, kInvalidInput };
const char* ToString(SpeedStatus s);

struct SpeedResult {
  SpeedStatus status = SpeedStatus::kInvalidInput;
  Quintic profile;             // the chosen (or, when infeasible, the least violating) profile
  double t_e = 0.0;            // [s]
  double v_end = 0.0;          // [m/s]
  double jerk_integral = 0.0;  // [m^2/s^5]
  double cost = 0.0;           // [-] (16.a)
  SpeedCheck check;            // re-check of `profile`
  bool polished = false;       // the golden section or COBYLA improved on the grid optimum
  int checks = 0;              // constraint checks done
  int evaluations = 0;         // NLopt evaluations
  std::string message;
};

/// Solves eq. 16 for one conflict point (see the header comment). Never throws; infeasibility
/// reports the failing constraint of the least violating candidate in `check`.
SpeedResult SolveSpeed(const SpeedProblem& p, const SpeedNormalisation& n,
                       const SpeedOptions& options = {});

/// A speed plan of consecutive pieces; piece k starts at time t_start[k] and station s_start[k].
/// After the last piece the motion continues at the final speed with zero acceleration (a stop
/// plan therefore stands still).
struct SpeedPlan {
  std::vector<Quintic> pieces;
  std::vector<double> t_start, s_start;  // [s], [m]

  /// Appends a piece at the current end time and station.
  void Append(const Quintic& q);
  double duration() const;  // [s]
  double length() const;    // [m] station at the end of the last piece
  /// s, v, a, jerk at time t [s] from the plan's start.
  MotionSample At(double t) const;
};

/// Result of the exit-segment and stop planners.
struct SpeedPlanResult {
  SpeedStatus status = SpeedStatus::kInvalidInput;
  SpeedPlan plan;
  double target_speed = 0.0;  // [m/s] exit: speed reached; stop: 0
  SpeedCheck check;           // of the worst piece
  std::string message;
};

/// Exit segment from P_c (speed v_c, accel 0, since s''(T_e) = 0) over `exit_length` [m]: a
/// quintic ramp with a = 0 at both ends to v_t = min(v_exit, v_max, sqrt(a_lat,max / max|kappa|))
/// followed by a constant-speed piece to D. The ramp (a_5 = 0) has the smoothstep speed
/// v_c + (v_t - v_c)(3 x^2 - 2 x^3), x = t/T, peak |accel| 1.5 |dv|/T and peak |jerk| 6 |dv|/T^2;
/// T is the shortest duration within the accel and jerk bounds. When the ramp does not fit in
/// `exit_length`, an accelerating ramp aims at the highest speed that fits; a decelerating one
/// that does not fit is infeasible (kStopDistance). `curvature` is |kappa| along the exit (s from
/// P_c). Every piece is re-checked.
SpeedPlanResult PlanExitSpeed(double v_c, double exit_length, double v_exit,
                              const CurvatureTable& curvature, const SpeedLimits& limits);

/// Comfortable stop: from (v0, a0) to standstill (s' = s'' = 0) exactly at `stop_distance` [m]
/// with a quintic whose duration minimises the jerk integral among the durations in
/// [0.1 s, max_duration] that satisfy every bound (no reversing, accel and jerk limits, lateral
/// along `curvature`). Infeasible (e.g. the distance is too short for a_min) reports the failing
/// constraint of the least violating duration. v0 = 0 with a0 = 0 and stop_distance = 0 gives a
/// standstill plan.
SpeedPlanResult PlanComfortableStop(double v0, double a0, double stop_distance,
                                    const CurvatureTable& curvature, const SpeedLimits& limits,
                                    double max_duration = 30.0);

/// Comfortable arrival: the same from (v0, a0) to s' = v_end, s'' = 0 exactly at `distance`
/// [m] (PlanComfortableStop is the case v_end = 0); the ICMP's YIELD approach slows with it to
/// the roll speed before the stop (docs/design.md, ICMP step 10).
SpeedPlanResult PlanComfortableArrival(double v0, double a0, double distance, double v_end,
                                       const CurvatureTable& curvature, const SpeedLimits& limits,
                                       double max_duration = 30.0);

/// Samples `plan` along `path` every dt [s] (0.05–0.1 s) from absolute time t0 to the plan's end
/// (plus `hold` seconds of the final state), positions and headings from the path.
Trajectory SampleTrajectory(const SpeedPlan& plan, const Path& path, double t0, double dt,
                            double hold = 0.0);

}  // namespace turnlab::planner
