#include "planner/drivability.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "common/angles.h"
#include "vehicles/bullet_rollout.h"

namespace turnlab::planner {
namespace {

constexpr double kTimeEps = 1e-6;          // [s] shortest pair considered
constexpr double kRateTol = 1e-5;          // [rad/s] golden-section tolerance of the steer rate
constexpr double kAccelTol = 1e-4;         // [m/s^2] golden-section tolerance of the acceleration
constexpr double kRefineBracket = 0.02;    // [rad/s] half-width of the final steer-rate search
constexpr int kGaussNewtonIterations = 4;  // [-] iterations of the fast path
constexpr double kConverged = 1e-6;        // [-] score below which Gauss-Newton stops
constexpr double kDiffA = 1e-4;            // [m/s^2] finite-difference step of the acceleration
constexpr double kDiffR = 1e-5;            // [rad/s] finite-difference step of the steer rate
constexpr double kGolden = 0.6180339887498949;  // (sqrt(5) - 1) / 2

// Three-point Gauss-Legendre nodes and weights on [-1, 1] (exact to degree 5; over a pair the
// integrand v(t) cos(yaw(t)) is smooth and its error is below 1e-9 m at 0.1 s).
constexpr double kGlX[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
constexpr double kGlW[3] = {0.5555555555555556, 0.8888888888888888, 0.5555555555555556};

// One pair's data, fixed over the search.
struct PairProblem {
  double dt = 0.0;  // [s]
  Vec2 p0;          // [m]
  double yaw0 = 0.0;
  double v0 = 0.0;       // [m/s]
  double d0 = 0.0;       // [rad] initial steer, clamped
  double tan_c[5] = {};  // Taylor coefficients of tan(d0 + e) in e, divided by L
  Vec2 p1;               // [m] planned end position
  double yaw1 = 0.0;
  double v1 = 0.0;
  double d1 = 0.0;  // [rad] planned end steer atan(L kappa_1) (not clamped)
  double w_p = 0.0, w_h = 0.0, w_d = 0.0, w_v = 0.0;  // 1 / threshold, 0 when not checked
  double a_lo = 0.0, a_hi = 0.0;                      // [m/s^2]
  double r_lo = 0.0, r_hi = 0.0;                      // [rad/s]
};

// The model rolled forward under (a, r): the errors against the planned end state and the
// weighted signed residuals (x, y, heading, steer, speed) for the Gauss-Newton step.
struct Evaluation {
  PairError e;
  double res[5] = {};
};

Evaluation Evaluate(const PairProblem& q, double a, double r) {
  // time moving: the car stops at v = 0 and stays
  double te = q.dt;
  if (a < 0.0 && q.v0 + a * q.dt < 0.0) te = q.v0 > 0.0 ? -q.v0 / a : 0.0;
  // yaw'(t) = (v0 + a t) sum_i b_i t^i with b_i = tan_c[i] r^i (tan_c already over L)
  double b[5];
  double rp = 1.0;
  for (int i = 0; i < 5; ++i) {
    b[i] = q.tan_c[i] * rp;
    rp *= r;
  }
  // yaw(t) - yaw0 = sum_{j=1..6} c_j t^j
  double c[7] = {0.0};
  c[1] = q.v0 * b[0];
  for (int i = 1; i < 5; ++i) c[i + 1] = (q.v0 * b[i] + a * b[i - 1]) / (i + 1);
  c[6] = a * b[4] / 6.0;
  auto yaw_at = [&c](double t) {
    double y = c[6];
    for (int j = 5; j >= 1; --j) y = y * t + c[j];
    return y * t;
  };
  // position by Gauss-Legendre over [0, te]
  Vec2 p = q.p0;
  if (te > 0.0) {
    const double half = 0.5 * te;
    for (int i = 0; i < 3; ++i) {
      const double t = half * (1.0 + kGlX[i]);
      const double yaw = q.yaw0 + yaw_at(t);
      const double w = kGlW[i] * half * (q.v0 + a * t);
      p.x += w * std::cos(yaw);
      p.y += w * std::sin(yaw);
    }
  }
  double dh = q.yaw0 + yaw_at(te) - q.yaw1;
  if (std::abs(dh) > kPi) dh = AngleDiff(dh, 0.0);
  Evaluation ev;
  PairError& e = ev.e;
  const Vec2 dp = p - q.p1;
  const double dd = q.d0 + r * q.dt - q.d1;
  const double dv = std::max(0.0, q.v0 + a * q.dt) - q.v1;
  e.accel = a;
  e.steer_rate = r;
  e.position_m = std::sqrt(dp.x * dp.x + dp.y * dp.y);
  e.heading_rad = std::abs(dh);
  e.steer_rad = std::abs(dd);
  e.speed_mps = std::abs(dv);
  e.score = std::max(std::max(e.position_m * q.w_p, e.heading_rad * q.w_h),
                     std::max(e.steer_rad * q.w_d, e.speed_mps * q.w_v));
  ev.res[0] = dp.x * q.w_p;
  ev.res[1] = dp.y * q.w_p;
  ev.res[2] = dh * q.w_h;
  ev.res[3] = dd * q.w_d;
  ev.res[4] = dv * q.w_v;
  return ev;
}

// Golden-section search of f over [lo, hi] down to `tol`; returns the best point evaluated,
// also updating `best` when it improves on it.
template <class F>
void GoldenSection(double lo, double hi, double tol, F&& f, PairError& best) {
  if (!(hi > lo)) {
    const PairError e = f(lo);
    if (e.score < best.score) best = e;
    return;
  }
  double x1 = hi - kGolden * (hi - lo), x2 = lo + kGolden * (hi - lo);
  PairError f1 = f(x1), f2 = f(x2);
  while (hi - lo > tol) {
    if (f1.score <= f2.score) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - kGolden * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + kGolden * (hi - lo);
      f2 = f(x2);
    }
  }
  if (f1.score < best.score) best = f1;
  if (f2.score < best.score) best = f2;
}

// The acceleration a whose distance in dt from v0 (v0 dt + a dt^2 / 2, or v0^2 / (2 |a|) when
// the car stops within dt) equals the station change ds; -infinity when ds <= 0 < v0.
double AccelForDistance(double v0, double ds, double dt) {
  if (ds >= 0.5 * v0 * dt) return 2.0 * (ds - v0 * dt) / (dt * dt);
  if (ds > 0.0) return -v0 * v0 / (2.0 * ds);
  return -std::numeric_limits<double>::infinity();
}

bool IsFinite(const TrajectoryPoint& p) {
  return std::isfinite(p.t) && std::isfinite(p.s) && turnlab::IsFinite(p.position) &&
         std::isfinite(p.yaw) && std::isfinite(p.curvature) && std::isfinite(p.speed) &&
         std::isfinite(p.accel);
}

void ThrowIfInvalid(const std::vector<std::string>& errors, const char* what) {
  if (errors.empty()) return;
  std::string msg = std::string("drivability: invalid ") + what + ": " + errors.front();
  for (std::size_t i = 1; i < errors.size(); ++i) msg += "; " + errors[i];
  throw std::invalid_argument(msg);
}

std::string Format(const char* fmt, double a, double b, double c, double d) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
  return buf;
}

// Folds one pair's errors into the report.
void Accumulate(DrivabilityReport& r, int k, double t_from, double t_to, const PairError& e) {
  ++r.pairs_checked;
  if (e.score > 1.0) {
    ++r.failed_pairs;
    if (r.first_failed_pair < 0) r.first_failed_pair = k;
  }
  if (r.worst_pair < 0 || e.score > r.worst.score) {
    r.worst_pair = k;
    r.t_from = t_from;
    r.t_to = t_to;
    r.worst = e;
  }
  r.worst_position_error_m = std::max(r.worst_position_error_m, e.position_m);
  r.worst_heading_error_rad = std::max(r.worst_heading_error_rad, e.heading_rad);
  r.worst_steer_error_rad = std::max(r.worst_steer_error_rad, e.steer_rad);
  r.worst_speed_error_mps = std::max(r.worst_speed_error_mps, e.speed_mps);
}

// One "name e > tol" clause per failing component, or the largest ratio when none fails.
std::string DescribeErrors(const PairError& e, double tol_p, double tol_h, double tol_d,
                           double tol_v) {
  std::string s;
  auto add = [&s](const char* name, double err, double tol, const char* unit) {
    if (tol <= 0.0 || err <= tol) return;
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s%s error %.4g %s > %.4g %s (%.2fx)", s.empty() ? "" : ", ",
                  name, err, unit, tol, unit, err / tol);
    s += buf;
  };
  add("position", e.position_m, tol_p, "m");
  add("heading", e.heading_rad, tol_h, "rad");
  add("steer", e.steer_rad, tol_d, "rad");
  add("speed", e.speed_mps, tol_v, "m/s");
  return s;
}

void Finish(DrivabilityReport& r, double tol_p, double tol_h, double tol_d, double tol_v) {
  r.passed = r.failed_pairs == 0;
  if (r.pairs_checked == 0) {
    r.message = r.model + ": no pairs to check (fewer than two states)";
    return;
  }
  const std::string where = "pair " + std::to_string(r.worst_pair) +
                            Format(" (t %.2f -> %.2f s)", r.t_from, r.t_to, 0.0, 0.0);
  if (r.passed) {
    r.message =
        r.model + ": drivable, " + std::to_string(r.pairs_checked) + " pairs; worst " + where +
        Format(": position %.4g m, heading %.4g rad, steer %.4g rad, speed %.4g m/s",
               r.worst.position_m, r.worst.heading_rad, r.worst.steer_rad, r.worst.speed_mps);
    return;
  }
  r.message = r.model + ": not drivable, " + std::to_string(r.failed_pairs) + " of " +
              std::to_string(r.pairs_checked) + " pairs fail (first: pair " +
              std::to_string(r.first_failed_pair) + "); worst " + where + ": " +
              DescribeErrors(r.worst, tol_p, tol_h, tol_d, tol_v);
}

// The times t_0, t_0 + dt, ..., and the plan's end (when it is more than kTimeEps past the last).
template <class F>
void ForEachPairTime(const Trajectory& plan, double dt, F&& f) {
  const double t0 = plan.start_time(), t1 = plan.end_time();
  const long long n = static_cast<long long>(std::floor((t1 - t0) / dt + 1e-9));
  double prev = t0;
  for (long long k = 1; k <= n + 1; ++k) {
    const double t = k <= n ? t0 + k * dt : t1;
    if (t - prev <= kTimeEps) continue;
    if (!f(static_cast<int>(k - 1), prev, t)) return;
    prev = t;
  }
}

// The first non-finite state's index, or -1.
int FirstNonFinite(const Trajectory& plan) {
  for (std::size_t i = 0; i < plan.points.size(); ++i) {
    if (!IsFinite(plan.points[i])) return static_cast<int>(i);
  }
  return -1;
}

DrivabilityReport NonFiniteReport(const std::string& model, int index) {
  DrivabilityReport r;
  r.model = model;
  r.passed = false;
  r.message = model + ": not drivable, plan state " + std::to_string(index) + " is not finite";
  return r;
}

}  // namespace

std::vector<std::string> DrivabilityOptions::Validate() const {
  std::vector<std::string> errors = ValidateFields(*this);
  if (errors.empty() && max_steer_rate_radps * pair_dt_s > 0.1) {
    errors.push_back(Format(
        "max_steer_rate_radps * pair_dt_s = %.4g rad: expected <= 0.1 (accuracy of the model)",
        max_steer_rate_radps * pair_dt_s, 0.0, 0.0, 0.0));
  }
  return errors;
}

PairError MinPairError(const TrajectoryPoint& from, const TrajectoryPoint& to,
                       const vehicles::VehicleParams& vehicle, const DrivabilityOptions& options) {
  const double L = vehicle.wheelbase_m;
  const double d_max = vehicle.max_steer_rad;
  PairProblem q;
  q.dt = to.t - from.t;
  q.p0 = from.position;
  q.yaw0 = from.yaw;
  q.v0 = std::max(0.0, from.speed);
  q.d0 = std::clamp(std::atan(L * from.curvature), -d_max, d_max);
  // Taylor coefficients of tan(d0 + e): tan, sec^2, tan sec^2, sec^2 (1 + 3 tan^2) / 3,
  // tan sec^2 (2 + 3 tan^2) / 3
  const double T = std::tan(q.d0), S = 1.0 + T * T;
  q.tan_c[0] = T / L;
  q.tan_c[1] = S / L;
  q.tan_c[2] = T * S / L;
  q.tan_c[3] = S * (1.0 + 3.0 * T * T) / (3.0 * L);
  q.tan_c[4] = T * S * (2.0 + 3.0 * T * T) / (3.0 * L);
  q.p1 = to.position;
  q.yaw1 = to.yaw;
  q.v1 = std::max(0.0, to.speed);
  q.d1 = std::atan(L * to.curvature);
  q.w_p = 1.0 / options.position_tol_m;
  q.w_h = 1.0 / options.heading_tol_rad;
  q.w_d = options.check_steer ? 1.0 / options.steer_tol_rad : 0.0;
  q.w_v = options.check_speed ? 1.0 / options.speed_tol_mps : 0.0;
  q.a_lo = -vehicle.max_decel_mps2;
  q.a_hi = vehicle.max_accel_mps2;
  const double r_max = options.max_steer_rate_radps;
  q.r_lo = std::max(-r_max, (-d_max - q.d0) / q.dt);
  q.r_hi = std::min(r_max, (d_max - q.d0) / q.dt);

  // (1) acceleration in closed form: the minimax of the station mismatch
  // |d(a) - ds| / tol_p (slope dt^2 / 2) and the speed mismatch |v(a) - v1| / tol_v (slope dt)
  const double ds = std::max(0.0, to.s - from.s);
  const double a_s = AccelForDistance(q.v0, ds, q.dt);
  const double a_v = q.v1 > 0.0 ? (q.v1 - q.v0) / q.dt : -q.v0 / q.dt;
  double a0 = a_s;
  if (q.w_v > 0.0 && std::isfinite(a_s)) {
    const double ws = 0.5 * q.dt * q.dt * q.w_p, wv = q.dt * q.w_v;
    a0 = (ws * a_s + wv * a_v) / (ws + wv);
  } else if (!std::isfinite(a_s)) {
    a0 = q.w_v > 0.0 ? a_v : q.a_lo;
  }
  a0 = std::clamp(a0, q.a_lo, q.a_hi);
  // steer rate guess: the one reaching the planned end steer
  const double r0 = std::clamp((q.d1 - q.d0) / q.dt, q.r_lo, q.r_hi);

  // (2) projected Gauss-Newton on the weighted residuals (forward-difference Jacobian, box
  // clamped, Levenberg damping for a column that vanishes, e.g. r at standstill)
  Evaluation cur = Evaluate(q, a0, r0);
  PairError best = cur.e;
  double a = a0, r = r0;
  for (int it = 0; it < kGaussNewtonIterations && best.score > kConverged; ++it) {
    const double ha = a + kDiffA <= q.a_hi ? kDiffA : -kDiffA;
    const double hr = r + kDiffR <= q.r_hi ? kDiffR : -kDiffR;
    const Evaluation ea = Evaluate(q, a + ha, r), er = Evaluate(q, a, r + hr);
    double jaa = 0.0, jar = 0.0, jrr = 0.0, ga = 0.0, gr = 0.0;
    for (int i = 0; i < 5; ++i) {
      const double da = (ea.res[i] - cur.res[i]) / ha, dr = (er.res[i] - cur.res[i]) / hr;
      jaa += da * da;
      jar += da * dr;
      jrr += dr * dr;
      ga += da * cur.res[i];
      gr += dr * cur.res[i];
    }
    jaa += 1e-9 * (1.0 + jaa);
    jrr += 1e-9 * (1.0 + jrr);
    const double det = jaa * jrr - jar * jar;
    const double step_a = -(jrr * ga - jar * gr) / det, step_r = -(jaa * gr - jar * ga) / det;
    a = std::clamp(a + step_a, q.a_lo, q.a_hi);
    r = std::clamp(r + step_r, q.r_lo, q.r_hi);
    cur = Evaluate(q, a, r);
    if (cur.e.score < best.score) best = cur.e;
  }
  // a pass is proven by the point found; otherwise find the true minimax J* by (3) a
  // golden-section search over the steer rate, (4) over the acceleration at that rate, (5) over
  // the steer rate again in a narrow bracket
  if (best.score <= 1.0) return best;
  a = best.accel;
  GoldenSection(
      q.r_lo, q.r_hi, kRateTol, [&](double x) { return Evaluate(q, a, x).e; }, best);
  r = best.steer_rate;
  GoldenSection(
      q.a_lo, q.a_hi, kAccelTol, [&](double x) { return Evaluate(q, x, r).e; }, best);
  a = best.accel;
  GoldenSection(
      std::max(q.r_lo, best.steer_rate - kRefineBracket),
      std::min(q.r_hi, best.steer_rate + kRefineBracket), kRateTol,
      [&](double x) { return Evaluate(q, a, x).e; }, best);
  return best;
}

KinematicBicycleChecker::KinematicBicycleChecker(const vehicles::VehicleParams& vehicle,
                                                 const DrivabilityOptions& options)
    : vehicle_(vehicle), options_(options) {
  ThrowIfInvalid(options.Validate(), "options");
  ThrowIfInvalid(ValidateFields(vehicle, "vehicle."), "vehicle");
}

DrivabilityReport KinematicBicycleChecker::Check(const Trajectory& plan) const {
  DrivabilityReport r;
  r.model = "kinematic";
  if (const int bad = FirstNonFinite(plan); bad >= 0) return NonFiniteReport(r.model, bad);
  if (plan.points.size() >= 2) {
    TrajectoryPoint from = plan.At(plan.start_time());
    ForEachPairTime(plan, options_.pair_dt_s, [&](int k, double t_from, double t_to) {
      const TrajectoryPoint to = plan.At(t_to);
      Accumulate(r, k, t_from, t_to, MinPairError(from, to, vehicle_, options_));
      from = to;
      return !(options_.stop_at_first_failure && r.failed_pairs > 0);
    });
  }
  Finish(r, options_.position_tol_m, options_.heading_tol_rad,
         options_.check_steer ? options_.steer_tol_rad : 0.0,
         options_.check_speed ? options_.speed_tol_mps : 0.0);
  return r;
}

BulletRolloutChecker::BulletRolloutChecker(const vehicles::VehicleParams& vehicle,
                                           const vehicles::ControllerParams& controller,
                                           const DrivabilityOptions& options)
    : vehicle_(vehicle), controller_(controller), options_(options) {
  ThrowIfInvalid(options.Validate(), "options");
  ThrowIfInvalid(ValidateFields(vehicle, "vehicle."), "vehicle");
  ThrowIfInvalid(ValidateFields(controller, "controller."), "controller");
}

DrivabilityReport BulletRolloutChecker::Check(const Trajectory& plan) const {
  DrivabilityReport r;
  r.model = "bullet";
  if (const int bad = FirstNonFinite(plan); bad >= 0) return NonFiniteReport(r.model, bad);
  const double tol_p = options_.bullet_position_tol_m, tol_h = options_.bullet_heading_tol_rad;
  if (plan.points.size() >= 2) {
    if (plan.path.empty()) {
      throw std::invalid_argument("drivability (bullet): the plan's path has fewer than 2 points");
    }
    // the car starts in the plan's first state, steering its curvature
    const TrajectoryPoint p0 = plan.points.front();
    VehicleState start;
    start.t = p0.t;
    start.position = p0.position;
    start.yaw = p0.yaw;
    start.speed = std::max(0.0, p0.speed);
    start.accel = p0.accel;
    start.steer = std::clamp(std::atan(vehicle_.wheelbase_m * p0.curvature),
                             -vehicle_.max_steer_rad, vehicle_.max_steer_rad);
    start.yaw_rate = start.speed * std::tan(start.steer) / vehicle_.wheelbase_m;
    const double duration = plan.end_time() - plan.start_time();
    const std::vector<VehicleState> run =
        vehicles::RolloutBullet(vehicle_, controller_, start, plan, duration, options_.pair_dt_s);
    // the rollout records every round(pair_dt / 0.01) physics steps
    const long long expected =
        std::llround(duration / 0.01) / std::max(1LL, std::llround(options_.pair_dt_s / 0.01));
    for (std::size_t i = 1; i < run.size(); ++i) {
      const VehicleState& s = run[i];
      const TrajectoryPoint p = plan.At(s.t);
      PairError e;
      e.position_m = Distance(s.position, p.position);
      e.heading_rad = std::abs(AngleDiff(s.yaw, p.yaw));
      e.speed_mps = std::abs(s.speed - std::max(0.0, p.speed));
      e.score = std::max(e.position_m / tol_p, e.heading_rad / tol_h);
      Accumulate(r, static_cast<int>(i - 1), run[i - 1].t, s.t, e);
    }
    if (static_cast<long long>(run.size()) - 1 < expected) {
      Finish(r, tol_p, tol_h, 0.0, 0.0);
      r.passed = false;
      r.message = Format("bullet: not drivable, the simulation became non-finite after t = %.2f s",
                         run.back().t, 0.0, 0.0, 0.0);
      return r;
    }
  }
  Finish(r, tol_p, tol_h, 0.0, 0.0);
  return r;
}

std::unique_ptr<VehicleModelChecker> MakeVehicleModelChecker(
    const DrivabilityOptions& options, const vehicles::VehicleParams& vehicle,
    const vehicles::ControllerParams& controller) {
  ThrowIfInvalid(options.Validate(), "options");
  if (options.model == DrivabilityModel::kBullet) {
    return std::make_unique<BulletRolloutChecker>(vehicle, controller, options);
  }
  return std::make_unique<KinematicBicycleChecker>(vehicle, options);
}

DrivabilityReport CheckDrivability(const Trajectory& plan, const vehicles::VehicleParams& vehicle,
                                   const DrivabilityOptions& options,
                                   const vehicles::ControllerParams& controller) {
  return MakeVehicleModelChecker(options, vehicle, controller)->Check(plan);
}

}  // namespace turnlab::planner
