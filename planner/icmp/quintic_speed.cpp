#include "planner/icmp/quintic_speed.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <nlopt.hpp>
#include <sstream>
#include <string>

#include "common/format.h"

namespace turnlab::planner {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kFeasibleScore = 1e-9;  // normalised violation still counted as satisfied
constexpr double kMinDuration = 0.05;    // [s] shortest T_e considered
}  // namespace

// ---------------------------------------------------------------------------------------------
// curvature table

CurvatureTable CurvatureTable::FromPath(const Path& path, double s_begin, double s_end) {
  CurvatureTable t;
  if (path.empty() || s_end <= s_begin) return t;
  t.s.push_back(0.0);
  t.abs_kappa.push_back(std::abs(path.CurvatureAt(s_begin)));
  for (const PathPoint& p : path.points()) {
    if (p.s > s_begin && p.s < s_end) {
      t.s.push_back(p.s - s_begin);
      t.abs_kappa.push_back(std::abs(p.curvature));
    }
  }
  t.s.push_back(s_end - s_begin);
  t.abs_kappa.push_back(std::abs(path.CurvatureAt(s_end)));
  return t;
}

CurvatureTable CurvatureTable::FromFunction(const std::function<double(double)>& kappa,
                                            double length, double ds) {
  CurvatureTable t;
  if (!kappa || length <= 0.0 || ds <= 0.0) return t;
  const int n = std::max(1, static_cast<int>(std::ceil(length / ds)));
  for (int i = 0; i <= n; ++i) {
    const double s = length * i / n;
    t.s.push_back(s);
    t.abs_kappa.push_back(std::abs(kappa(s)));
  }
  return t;
}

double CurvatureTable::BoundAt(double s_query) const {
  if (s.empty()) return 0.0;
  if (s_query <= s.front()) return abs_kappa.front();
  if (s_query >= s.back()) return abs_kappa.back();
  const auto it = std::upper_bound(s.begin(), s.end(), s_query);
  const std::size_t i = static_cast<std::size_t>(it - s.begin());  // s[i-1] <= s_query < s[i]
  return std::max(abs_kappa[i - 1], abs_kappa[i]);
}

double CurvatureTable::BoundOver(double s_a, double s_b) const {
  if (s.empty()) return 0.0;
  const auto bin = [this](double x) -> std::size_t {  // knot index at or before x
    if (x <= s.front()) return 0;
    const auto it = std::upper_bound(s.begin(), s.end(), x);
    return static_cast<std::size_t>(it - s.begin()) - 1;
  };
  const std::size_t i0 = bin(s_a), i1 = std::min(bin(s_b) + 1, s.size() - 1);
  double m = 0.0;
  for (std::size_t i = i0; i <= i1; ++i) m = std::max(m, abs_kappa[i]);
  return m;
}

double CurvatureTable::Max() const {
  return abs_kappa.empty() ? 0.0 : *std::max_element(abs_kappa.begin(), abs_kappa.end());
}

namespace {

// The part of `t` on [s0, s1], re-based to 0; end knots carry the bound of their bin.
CurvatureTable Slice(const CurvatureTable& t, double s0, double s1) {
  CurvatureTable r;
  if (t.s.empty() || s1 <= s0) return r;
  r.s.push_back(0.0);
  r.abs_kappa.push_back(t.BoundAt(s0));
  for (std::size_t i = 0; i < t.s.size(); ++i) {
    if (t.s[i] > s0 && t.s[i] < s1) {
      r.s.push_back(t.s[i] - s0);
      r.abs_kappa.push_back(t.abs_kappa[i]);
    }
  }
  r.s.push_back(s1 - s0);
  r.abs_kappa.push_back(t.BoundAt(s1));
  return r;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// quintic

double Quintic::Position(double t) const {
  return a[0] + t * (a[1] + t * (a[2] + t * (a[3] + t * (a[4] + t * a[5]))));
}
double Quintic::Speed(double t) const {
  return a[1] + t * (2 * a[2] + t * (3 * a[3] + t * (4 * a[4] + t * 5 * a[5])));
}
double Quintic::Accel(double t) const {
  return 2 * a[2] + t * (6 * a[3] + t * (12 * a[4] + t * 20 * a[5]));
}
double Quintic::Jerk(double t) const { return 6 * a[3] + t * (24 * a[4] + t * 60 * a[5]); }

Quintic FitQuintic(double v0, double a0, double length, double T, double v_end) {
  // eqs. 16.b–e with s'(T) = v_end and s''(T) = 0
  const double e0 = length - v0 * T - 0.5 * a0 * T * T;
  const double e1 = v_end - v0 - a0 * T;
  const double e2 = -a0;
  const double T2 = T * T, T3 = T2 * T;
  Quintic q;
  q.duration = T;
  q.a = {0.0,
         v0,
         0.5 * a0,
         (10 * e0 - 4 * e1 * T + 0.5 * e2 * T2) / T3,
         (-15 * e0 + 7 * e1 * T - e2 * T2) / (T3 * T),
         (6 * e0 - 3 * e1 * T + 0.5 * e2 * T2) / (T3 * T2)};
  return q;
}

double JerkIntegral(const Quintic& q) {
  // int_0^T (c0 + c1 t + c2 t^2)^2 dt
  const double c0 = 6 * q.a[3], c1 = 24 * q.a[4], c2 = 60 * q.a[5], T = q.duration;
  const double T2 = T * T, T3 = T2 * T;
  return c0 * c0 * T + c0 * c1 * T2 + (c1 * c1 + 2 * c0 * c2) * T3 / 3 + c1 * c2 * T3 * T / 2 +
         c2 * c2 * T3 * T2 / 5;
}

double JerkOptimalEndSpeed(double v0, double a0, double length, double T) {
  // J(v) = A + 2 B v + C v^2 exactly, from three evaluations
  const double j0 = JerkIntegral(FitQuintic(v0, a0, length, T, 0.0));
  const double jp = JerkIntegral(FitQuintic(v0, a0, length, T, 1.0));
  const double jm = JerkIntegral(FitQuintic(v0, a0, length, T, -1.0));
  const double c = 0.5 * (jp + jm) - j0;
  const double b = 0.25 * (jp - jm);
  return c > 0.0 ? -b / c : 0.0;
}

// ---------------------------------------------------------------------------------------------
// constraint check

const char* ToString(SpeedConstraint c) {
  switch (c) {
    case SpeedConstraint::kNone:
      return "none";
    case SpeedConstraint::kInput:
      return "input";
    case SpeedConstraint::kDuration:
      return "duration";
    case SpeedConstraint::kEndSpeed:
      return "end_speed";
    case SpeedConstraint::kBoundary:
      return "boundary";
    case SpeedConstraint::kSpeedMin:
      return "speed_min";
    case SpeedConstraint::kSpeedMax:
      return "speed_max";
    case SpeedConstraint::kAccelMin:
      return "accel_min";
    case SpeedConstraint::kAccelMax:
      return "accel_max";
    case SpeedConstraint::kJerkMin:
      return "jerk_min";
    case SpeedConstraint::kJerkMax:
      return "jerk_max";
    case SpeedConstraint::kLateral:
      return "lateral";
    case SpeedConstraint::kStopDistance:
      return "stop_distance";
  }
  return "?";
}

const char* ToString(SpeedStatus s) {
  switch (s) {
    case SpeedStatus::kOk:
      return "ok";
    case SpeedStatus::kInfeasible:
      return "infeasible";
    case SpeedStatus::kInvalidInput:
      return "invalid_input";
  }
  return "?";
}

namespace {

// Appends the roots in [lo, hi] of c0 + c1 t + c2 t^2 to `out` (n counts them).
void QuadraticRoots(double c0, double c1, double c2, double lo, double hi, double* out, int* n) {
  auto push = [&](double r) {
    if (r >= lo && r <= hi && std::isfinite(r)) out[(*n)++] = r;
  };
  const double scale = std::abs(c0) + std::abs(c1) + std::abs(c2);
  if (std::abs(c2) <= 1e-14 * scale) {
    if (c1 != 0.0) push(-c0 / c1);
    return;
  }
  const double disc = c1 * c1 - 4 * c2 * c0;
  if (disc < 0.0) return;
  const double sq = std::sqrt(disc);
  const double qq = -0.5 * (c1 + (c1 >= 0 ? sq : -sq));  // cancellation-free form
  push(qq / c2);
  if (qq != 0.0) push(c0 / qq);
  if (*n == 2 && out[0] > out[1]) std::swap(out[0], out[1]);
}

// Roots in [lo, hi] of the cubic c0 + c1 t + c2 t^2 + c3 t^3 (at most 3, ascending), without
// allocation: critical points in closed form, then safeguarded Newton on each monotone piece.
int CubicRoots(double c0, double c1, double c2, double c3, double lo, double hi, double* out) {
  const double scale = std::abs(c0) + std::abs(c1) + std::abs(c2) + std::abs(c3);
  int n = 0;
  if (scale == 0.0) return 0;
  if (std::abs(c3) <= 1e-14 * scale) {
    QuadraticRoots(c0, c1, c2, lo, hi, out, &n);
    return n;
  }
  const auto f = [&](double t) { return c0 + t * (c1 + t * (c2 + t * c3)); };
  const auto df = [&](double t) { return c1 + t * (2 * c2 + t * 3 * c3); };
  double crit[2];
  int nc = 0;
  QuadraticRoots(c1, 2 * c2, 3 * c3, lo, hi, crit, &nc);
  double knots[4];
  int nk = 0;
  knots[nk++] = lo;
  for (int i = 0; i < nc; ++i) {
    if (crit[i] > knots[nk - 1] && crit[i] < hi) knots[nk++] = crit[i];
  }
  knots[nk++] = hi;
  double fa = f(knots[0]);
  if (fa == 0.0) out[n++] = knots[0];
  for (int i = 1; i < nk; ++i) {
    double a = knots[i - 1], b = knots[i];
    const double fb = f(b);
    if (fb == 0.0) {
      out[n++] = b;
    } else if (fa != 0.0 && (fa < 0.0) != (fb < 0.0)) {
      double x = 0.5 * (a + b), fl = fa;
      for (int it = 0; it < 100; ++it) {
        const double fx = f(x);
        if (fx == 0.0) break;
        if ((fx < 0.0) == (fl < 0.0)) {
          a = x;
          fl = fx;
        } else {
          b = x;
        }
        if (b - a <= 1e-15 * std::max(1.0, std::abs(x))) break;
        const double d = df(x);
        const double xn = d != 0.0 ? x - fx / d : a - 1.0;
        if (xn > a && xn < b) {
          const bool done = std::abs(xn - x) <= 1e-15 * std::max(1.0, std::abs(x));
          x = xn;
          if (done) break;
        } else {
          x = 0.5 * (a + b);
        }
      }
      out[n++] = x;
    }
    fa = fb;
  }
  return n;
}

class Checker {
 public:
  Checker(SpeedCheck* out, bool with_message) : out_(out), with_message_(with_message) {
    out_->feasible = true;
    out_->score = -kInf;
    out_->bounds_score = -kInf;
  }
  // value - bound > 0 is a violation of `amount` = value - bound; `scale` normalises it
  void Add(SpeedConstraint c, double excess, double scale, double t) {
    const double score = excess / scale;
    if (c >= SpeedConstraint::kSpeedMin && c <= SpeedConstraint::kLateral) {
      out_->bounds_score = std::max(out_->bounds_score, score);
    }
    if (score > out_->score) {
      out_->score = score;
      if (score > kFeasibleScore) {
        out_->worst = c;
        out_->violation = excess;
        out_->time = t;
      }
    }
    if (score > kFeasibleScore) {
      out_->feasible = false;
      if (with_message_) {
        std::ostringstream os;
        os.precision(4);
        os << (out_->message.empty() ? "" : "; ") << ToString(c) << " violated by " << excess
           << " at t = " << t << " s";
        out_->message += os.str();
      }
    }
  }

 private:
  SpeedCheck* out_;
  bool with_message_;
};

}  // namespace

SpeedCheck CheckQuintic(const Quintic& q, const SpeedProblem& p, const SpeedLimits& lim,
                        bool with_message) {
  SpeedCheck out;
  Checker ck(&out, with_message);
  const double T = q.duration;
  // boundary conditions (eqs. 16.b–e, s''(T) = 0)
  const double bc = std::max({std::abs(q.Position(0.0)), std::abs(q.Speed(0.0) - p.v0),
                              std::abs(q.Accel(0.0) - p.a0), std::abs(q.Position(T) - p.length),
                              std::abs(q.Accel(T))});
  ck.Add(SpeedConstraint::kBoundary, bc - 1e-7 * std::max(1.0, p.length), std::max(1.0, p.length),
         T);
  // windows
  const double t_scale = std::max(1.0, p.t_hi);
  ck.Add(SpeedConstraint::kDuration, std::max(p.t_lo - T, T - p.t_hi), t_scale, T);
  const double v_end = q.Speed(T);
  ck.Add(SpeedConstraint::kEndSpeed, std::max(p.v_end_min - v_end, v_end - p.v_end_max),
         std::max(1.0, p.v_end_max), T);
  // speed extrema: ends and roots of s'' (a cubic)
  double v_lo = std::min(q.Speed(0.0), v_end), v_hi = std::max(q.Speed(0.0), v_end);
  double t_vlo = q.Speed(0.0) <= v_end ? 0.0 : T, t_vhi = q.Speed(0.0) >= v_end ? 0.0 : T;
  double accel_roots[3];
  const int n_accel_roots =
      CubicRoots(2 * q.a[2], 6 * q.a[3], 12 * q.a[4], 20 * q.a[5], 0.0, T, accel_roots);
  for (int i = 0; i < n_accel_roots; ++i) {
    const double r = accel_roots[i];
    const double v = q.Speed(r);
    if (v < v_lo) v_lo = v, t_vlo = r;
    if (v > v_hi) v_hi = v, t_vhi = r;
  }
  ck.Add(SpeedConstraint::kSpeedMin, -v_lo, lim.v_max, t_vlo);
  ck.Add(SpeedConstraint::kSpeedMax, v_hi - lim.v_max, lim.v_max, t_vhi);
  // acceleration extrema: ends and roots of s''' (a quadratic)
  double roots[2];
  int nr = 0;
  QuadraticRoots(6 * q.a[3], 24 * q.a[4], 60 * q.a[5], 0.0, T, roots, &nr);
  double acc_lo = std::min(q.Accel(0.0), q.Accel(T)), acc_hi = std::max(q.Accel(0.0), q.Accel(T));
  double t_alo = q.Accel(0.0) <= q.Accel(T) ? 0.0 : T, t_ahi = q.Accel(0.0) >= q.Accel(T) ? 0.0 : T;
  for (int i = 0; i < nr; ++i) {
    const double a = q.Accel(roots[i]);
    if (a < acc_lo) acc_lo = a, t_alo = roots[i];
    if (a > acc_hi) acc_hi = a, t_ahi = roots[i];
  }
  ck.Add(SpeedConstraint::kAccelMin, lim.a_min - acc_lo, -lim.a_min, t_alo);
  ck.Add(SpeedConstraint::kAccelMax, acc_hi - lim.a_max, lim.a_max, t_ahi);
  // jerk extrema: ends and the vertex of the quadratic s'''
  double j_lo = std::min(q.Jerk(0.0), q.Jerk(T)), j_hi = std::max(q.Jerk(0.0), q.Jerk(T));
  double t_jlo = q.Jerk(0.0) <= q.Jerk(T) ? 0.0 : T, t_jhi = q.Jerk(0.0) >= q.Jerk(T) ? 0.0 : T;
  if (q.a[5] != 0.0) {
    const double tv = -24 * q.a[4] / (120 * q.a[5]);
    if (tv > 0.0 && tv < T) {
      const double j = q.Jerk(tv);
      if (j < j_lo) j_lo = j, t_jlo = tv;
      if (j > j_hi) j_hi = j, t_jhi = tv;
    }
  }
  ck.Add(SpeedConstraint::kJerkMin, lim.jerk_min - j_lo, -lim.jerk_min, t_jlo);
  ck.Add(SpeedConstraint::kJerkMax, j_hi - lim.jerk_max, lim.jerk_max, t_jhi);
  // without a message, an already infeasible profile skips the lateral grid (its score stays a
  // positive lower bound of the largest violation)
  if (!with_message && !out.feasible) return out;
  // lateral acceleration: a cheap bound first (peak speed, largest |kappa|), else the time grid
  const double kmax = p.curvature.Max();
  const double v_peak = std::max(std::abs(v_lo), std::abs(v_hi));
  const double bound = v_peak * v_peak * kmax;
  if (bound <= lim.a_lat_max) {
    ck.Add(SpeedConstraint::kLateral, bound - lim.a_lat_max, lim.a_lat_max, t_vhi);
  } else {
    const int n = std::max(1, static_cast<int>(std::ceil(T / lim.lateral_dt - 1e-9)));
    double worst = -kInf, t_worst = 0.0;
    int r = 0;             // next speed extremum (roots of s'', ascending)
    std::size_t knot = 0;  // curvature knot at or before the current station
    double t_prev = 0.0, v_prev = q.Speed(0.0), s_prev = q.Position(0.0);
    for (int k = 1; k <= n; ++k) {
      const double t = T * k / n;
      const double v = q.Speed(t), s = q.Position(t);
      double v_peak_k = std::max(std::abs(v_prev), std::abs(v));
      while (r < n_accel_roots && accel_roots[r] <= t) {
        if (accel_roots[r] >= t_prev)
          v_peak_k = std::max(v_peak_k, std::abs(q.Speed(accel_roots[r])));
        ++r;
      }
      double kb;
      if (s >= s_prev) {  // forward motion: walk the knots (amortised O(1))
        const std::vector<double>& ks = p.curvature.s;
        const std::size_t i0 = knot;
        while (knot + 1 < ks.size() && ks[knot + 1] <= s) ++knot;
        kb = 0.0;
        for (std::size_t i = i0; i <= std::min(knot + 1, ks.size() - 1); ++i) {
          kb = std::max(kb, p.curvature.abs_kappa[i]);
        }
      } else {
        kb = p.curvature.BoundOver(s, s_prev);
      }
      const double lat = v_peak_k * v_peak_k * kb;
      if (lat > worst) worst = lat, t_worst = t;
      t_prev = t, v_prev = v, s_prev = s;
    }
    ck.Add(SpeedConstraint::kLateral, worst - lim.a_lat_max, lim.a_lat_max, t_worst);
  }
  if (out.feasible) out.worst = SpeedConstraint::kNone;
  return out;
}

// ---------------------------------------------------------------------------------------------
// normalisation and cost

SpeedNormalisation FixedNormalisation(const SpeedOptions& o) {
  return {0.0, o.jerk_range_m2ps5, 0.0, o.time_range_s};
}

SpeedNormalisation Normalisation(const std::vector<SpeedProblem>& problems, const SpeedOptions& o) {
  return o.normalisation == NormalisationMode::kFixed ? FixedNormalisation(o)
                                                      : PoolNormalisation(problems, o);
}

double SpeedCost(double jerk_integral, double duration, const SpeedNormalisation& n, double alpha) {
  const auto w = [](double x, double lo, double hi) {
    return hi > lo ? (x - lo) / (hi - lo) : 0.0;
  };
  return alpha * w(jerk_integral, n.jerk_min, n.jerk_max) +
         (1.0 - alpha) * w(duration, n.time_min, n.time_max);
}

namespace {

std::string ValidateProblem(const SpeedProblem& p) {
  for (double x : {p.v0, p.a0, p.length, p.t_lo, p.t_hi, p.v_end_min, p.v_end_max}) {
    if (!std::isfinite(x)) return "non-finite problem field";
  }
  if (p.v0 < 0.0) return "v0 < 0";
  if (p.length <= 0.0) return "length <= 0";
  if (p.curvature.s.size() != p.curvature.abs_kappa.size()) return "curvature table sizes differ";
  return "";
}

std::vector<double> TimeGrid(double lo, double hi, int n) {
  if (hi - lo < 1e-9) return {lo};
  std::vector<double> g(n);
  for (int i = 0; i < n; ++i) g[i] = lo + (hi - lo) * i / (n - 1);
  return g;
}

}  // namespace

SpeedNormalisation PoolNormalisation(const std::vector<SpeedProblem>& problems,
                                     const SpeedOptions& o) {
  SpeedNormalisation n{kInf, -kInf, kInf, -kInf};
  for (const SpeedProblem& p : problems) {
    if (!ValidateProblem(p).empty() || p.t_hi < p.t_lo || p.v_end_max < p.v_end_min) continue;
    const double t_lo = std::max(p.t_lo, kMinDuration);
    if (p.t_hi < t_lo) continue;
    for (double T : TimeGrid(t_lo, p.t_hi, o.time_grid)) {
      const double vs =
          std::clamp(JerkOptimalEndSpeed(p.v0, p.a0, p.length, T), p.v_end_min, p.v_end_max);
      const Quintic q = FitQuintic(p.v0, p.a0, p.length, T, vs);
      if (!CheckQuintic(q, p, o.limits, false).feasible) continue;
      const double j = JerkIntegral(q);
      n.jerk_min = std::min(n.jerk_min, j);
      n.jerk_max = std::max(n.jerk_max, j);
      n.time_min = std::min(n.time_min, T);
      n.time_max = std::max(n.time_max, T);
    }
  }
  if (!(n.jerk_min <= n.jerk_max)) return {};
  return n;
}

// ---------------------------------------------------------------------------------------------
// solver

namespace {

// Polishing variables: T_e and delta, with v_end = v*(T_e) + delta (v* the jerk-optimal end speed
// for T_e). Along delta = const the search follows the valley of the jerk integral, which makes
// the two coordinates nearly independent for COBYLA; the end-speed window is a constraint.
struct PolishData {
  const SpeedProblem* p;
  const SpeedNormalisation* n;
  const SpeedOptions* o;
  double t_fixed, delta_fixed;  // values of a variable that is not optimised
  bool opt_t, opt_v;
  int evaluations = 0;
  void Unpack(const double* x, double* T, double* v) const {
    int i = 0;
    *T = opt_t ? x[i++] : t_fixed;
    const double delta = opt_v ? x[i] : delta_fixed;
    *v = JerkOptimalEndSpeed(p->v0, p->a0, p->length, *T) + delta;
  }
};

double PolishObjective(unsigned, const double* x, double*, void* data) {
  auto* d = static_cast<PolishData*>(data);
  ++d->evaluations;
  double T, v;
  d->Unpack(x, &T, &v);
  const Quintic q = FitQuintic(d->p->v0, d->p->a0, d->p->length, T, v);
  return SpeedCost(JerkIntegral(q), T, *d->n, d->o->alpha);
}

double PolishConstraint(unsigned, const double* x, double*, void* data) {
  auto* d = static_cast<PolishData*>(data);
  double T, v;
  d->Unpack(x, &T, &v);
  const Quintic q = FitQuintic(d->p->v0, d->p->a0, d->p->length, T, v);
  return CheckQuintic(q, *d->p, d->o->limits, false).score + 1e-7;  // keep a small margin
}

}  // namespace

SpeedResult SolveSpeed(const SpeedProblem& p, const SpeedNormalisation& norm,
                       const SpeedOptions& o) {
  SpeedResult res;
  if (const auto errors = o.Validate(); !errors.empty()) {
    res.message = "invalid options: " + errors.front();
    res.check.worst = SpeedConstraint::kInput;
    return res;
  }
  if (const std::string e = ValidateProblem(p); !e.empty()) {
    res.message = "invalid problem: " + e;
    res.check.worst = SpeedConstraint::kInput;
    return res;
  }
  const double t_lo = std::max(p.t_lo, kMinDuration);
  res.status = SpeedStatus::kInfeasible;
  if (p.t_hi < t_lo) {
    res.check.worst = SpeedConstraint::kDuration;
    res.check.violation = t_lo - p.t_hi;
    res.message = "empty T_e window: T_hi < T_lo by " + std::to_string(t_lo - p.t_hi) + " s";
    return res;
  }
  if (p.v_end_max < p.v_end_min) {
    res.check.worst = SpeedConstraint::kEndSpeed;
    res.check.violation = p.v_end_min - p.v_end_max;
    res.message = "empty end-speed window: v_c,max < v_c,min by " +
                  std::to_string(p.v_end_min - p.v_end_max) + " m/s";
    return res;
  }

  // bracketing pass: (T_e, v_end) candidates ordered by cost, checked until one is feasible
  struct Candidate {
    double cost, T, v, jerk;
  };
  std::vector<Candidate> cands;
  const std::vector<double> times = TimeGrid(t_lo, p.t_hi, o.time_grid);
  cands.reserve(times.size() * (3 + o.speed_grid));
  for (double T : times) {
    const double vs =
        std::clamp(JerkOptimalEndSpeed(p.v0, p.a0, p.length, T), p.v_end_min, p.v_end_max);
    auto add = [&](double v) {
      const double j = JerkIntegral(FitQuintic(p.v0, p.a0, p.length, T, v));
      cands.push_back({SpeedCost(j, T, norm, o.alpha), T, v, j});
    };
    add(vs);
    if (p.v_end_max > p.v_end_min) {
      add(p.v_end_min);
      add(p.v_end_max);
      for (int k = 1; k <= o.speed_grid; ++k) {
        add(p.v_end_min + (p.v_end_max - p.v_end_min) * k / (o.speed_grid + 1));
      }
    }
  }
  std::stable_sort(cands.begin(), cands.end(),
                   [](const Candidate& a, const Candidate& b) { return a.cost < b.cost; });
  const Candidate* best = nullptr;
  const Candidate* least_bad = nullptr;
  double least_score = kInf;
  for (const Candidate& c : cands) {
    ++res.checks;
    const SpeedCheck chk =
        CheckQuintic(FitQuintic(p.v0, p.a0, p.length, c.T, c.v), p, o.limits, false);
    if (chk.feasible) {
      best = &c;
      break;
    }
    if (chk.score < least_score) {
      least_score = chk.score;
      least_bad = &c;
    }
  }
  if (!best) {
    res.profile = FitQuintic(p.v0, p.a0, p.length, least_bad->T, least_bad->v);
    res.t_e = least_bad->T;
    res.v_end = least_bad->v;
    res.jerk_integral = least_bad->jerk;
    res.cost = least_bad->cost;
    res.check = CheckQuintic(res.profile, p, o.limits, true);
    res.message = std::string("no feasible (T_e, v_end): least violating has ") +
                  ToString(res.check.worst) + " (" + res.check.message + ")";
    return res;
  }
  double T_best = best->T, v_best = best->v, cost_best = best->cost;

  // 1-D refinement: golden section in T between the grid neighbours along v = clamp(v*(T)),
  // infeasible points counting as +inf; only a feasible, cheaper point replaces the grid optimum
  bool hit_infeasible = false;  // the 1-D search met the feasibility boundary
  if (times.size() > 1) {
    const double dt = times[1] - times[0];
    const auto v_of = [&](double T) {
      return std::clamp(JerkOptimalEndSpeed(p.v0, p.a0, p.length, T), p.v_end_min, p.v_end_max);
    };
    const auto f = [&](double T) {
      ++res.checks;
      const Quintic q = FitQuintic(p.v0, p.a0, p.length, T, v_of(T));
      if (!CheckQuintic(q, p, o.limits, false).feasible) {
        hit_infeasible = true;
        return kInf;
      }
      return SpeedCost(JerkIntegral(q), T, norm, o.alpha);
    };
    double a = std::max(t_lo, T_best - dt), b = std::min(p.t_hi, T_best + dt);
    const double r = 0.5 * (std::sqrt(5.0) - 1.0);
    double c = b - r * (b - a), d = a + r * (b - a), fc = f(c), fd = f(d);
    for (int it = 0; it < 20; ++it) {
      if (fc < fd) {
        b = d, d = c, fd = fc, c = b - r * (b - a), fc = f(c);
      } else {
        a = c, c = d, fc = fd, d = a + r * (b - a), fd = f(d);
      }
    }
    const double T = fc < fd ? c : d, cost = std::min(fc, fd);
    if (cost < cost_best - 1e-12) {
      T_best = T;
      v_best = v_of(T);
      cost_best = cost;
      res.polished = true;
    }
  }

  // polishing: COBYLA on the free unknowns (T_e, delta), re-checked before use
  const double delta_best = v_best - JerkOptimalEndSpeed(p.v0, p.a0, p.length, T_best);
  PolishData data{
      &p, &norm, &o, T_best, delta_best, p.t_hi - t_lo > 1e-9, p.v_end_max - p.v_end_min > 1e-9};
  const unsigned nv = (data.opt_t ? 1 : 0) + (data.opt_v ? 1 : 0);
  // COBYLA only where a constraint binds: when none is active at the 1-D optimum, for each T_e
  // the best v_end is v*(T_e) and the 1-D search along it already found the optimum
  // the window bounds are handled exactly by the 1-D search (clamped v* is the best v_end in the
  // window, the T_e bracket ends at the window); the other bounds need COBYLA when active (the
  // margin check is only needed, and only made, when polishing is on)
  const auto active = [&] {
    return hit_infeasible ||
           CheckQuintic(FitQuintic(p.v0, p.a0, p.length, T_best, v_best), p, o.limits, false)
                   .bounds_score > -o.active_margin;
  };
  if (o.polish && nv > 0 && active()) {
    std::vector<double> x, lb, ub, step;
    const double dt = times.size() > 1 ? times[1] - times[0] : 0.0;
    if (data.opt_t) {
      x.push_back(T_best);
      lb.push_back(t_lo);
      ub.push_back(p.t_hi);
      step.push_back(0.25 * dt);
    }
    if (data.opt_v) {
      x.push_back(delta_best);
      lb.push_back(-50.0);
      ub.push_back(50.0);
      step.push_back(0.1 * (p.v_end_max - p.v_end_min));
    }
    try {
      nlopt::opt opt(nlopt::LN_COBYLA, nv);
      opt.set_lower_bounds(lb);
      opt.set_upper_bounds(ub);
      opt.set_min_objective(PolishObjective, &data);
      opt.add_inequality_constraint(PolishConstraint, &data, 0.0);
      opt.set_initial_step(step);
      opt.set_xtol_abs(1e-3);
      opt.set_ftol_abs(1e-6);
      opt.set_maxeval(o.max_evaluations);
      double f = 0.0;
      try {
        opt.optimize(x, f);
      } catch (const nlopt::roundoff_limited&) {
        // x holds the best point found; it is re-checked below like any other answer
      }
      double T, v;
      data.Unpack(x.data(), &T, &v);
      if (std::isfinite(T) && std::isfinite(v)) {
        const Quintic q = FitQuintic(p.v0, p.a0, p.length, T, v);
        const double cost = SpeedCost(JerkIntegral(q), T, norm, o.alpha);
        ++res.checks;
        if (cost < cost_best - 1e-12 && CheckQuintic(q, p, o.limits, false).feasible) {
          T_best = T;
          v_best = v;
          cost_best = cost;
          res.polished = true;
        }
      }
    } catch (const std::exception&) {
      // NLopt failure (invalid argument, out of memory...): the grid optimum stands
    }
    res.evaluations = data.evaluations;
  }

  // the answer, re-checked against every constraint
  res.profile = FitQuintic(p.v0, p.a0, p.length, T_best, v_best);
  res.t_e = T_best;
  res.v_end = v_best;
  res.jerk_integral = JerkIntegral(res.profile);
  res.cost = cost_best;
  res.check = CheckQuintic(res.profile, p, o.limits, true);
  ++res.checks;
  res.status = res.check.feasible ? SpeedStatus::kOk : SpeedStatus::kInfeasible;
  res.message = res.check.feasible ? (res.polished ? "grid + cobyla" : "grid") : res.check.message;
  return res;
}

// ---------------------------------------------------------------------------------------------
// plans

void SpeedPlan::Append(const Quintic& q) {
  const double t0 = duration(), s0 = length();
  pieces.push_back(q);
  t_start.push_back(t0);
  s_start.push_back(s0);
}

double SpeedPlan::duration() const {
  return pieces.empty() ? 0.0 : t_start.back() + pieces.back().duration;
}

double SpeedPlan::length() const {
  return pieces.empty() ? 0.0 : s_start.back() + pieces.back().Position(pieces.back().duration);
}

MotionSample SpeedPlan::At(double t) const {
  if (pieces.empty()) return {};
  t = std::max(t, 0.0);
  if (t >= duration()) {
    const Quintic& q = pieces.back();
    const double v = q.Speed(q.duration);
    return {length() + v * (t - duration()), v, 0.0, 0.0};
  }
  const auto it = std::upper_bound(t_start.begin(), t_start.end(), t);
  const std::size_t k = static_cast<std::size_t>(it - t_start.begin()) - 1;
  const Quintic& q = pieces[k];
  const double u = t - t_start[k];
  return {s_start[k] + q.Position(u), q.Speed(u), q.Accel(u), q.Jerk(u)};
}

namespace {

// The problem a single piece answers, for re-checking it.
SpeedProblem PieceProblem(const Quintic& q, const CurvatureTable& kappa) {
  SpeedProblem p;
  p.v0 = q.Speed(0.0);
  p.a0 = q.Accel(0.0);
  p.length = q.Position(q.duration);
  p.t_lo = p.t_hi = q.duration;
  p.v_end_min = p.v_end_max = q.Speed(q.duration);
  p.curvature = kappa;
  return p;
}

// Smoothstep ramp duration from dv within the accel and jerk bounds.
double RampDuration(double dv, const SpeedLimits& lim) {
  if (dv == 0.0) return 0.0;
  const double a_lim = dv > 0.0 ? lim.a_max : -lim.a_min;
  const double j_lim = std::min(lim.jerk_max, -lim.jerk_min);
  return std::max(1.5 * std::abs(dv) / a_lim, std::sqrt(6.0 * std::abs(dv) / j_lim));
}

}  // namespace

SpeedPlanResult PlanExitSpeed(double v_c, double exit_length, double v_exit,
                              const CurvatureTable& curvature, const SpeedLimits& lim) {
  SpeedPlanResult res;
  if (!std::isfinite(v_c) || !std::isfinite(exit_length) || !std::isfinite(v_exit) || v_c < 0.0 ||
      exit_length <= 0.0 || v_exit <= 0.0) {
    res.message = "invalid input: needs v_c >= 0, exit_length > 0, v_exit > 0";
    res.check.worst = SpeedConstraint::kInput;
    return res;
  }
  const double kmax = curvature.Max();
  double v_t = std::min({v_exit, lim.v_max, kmax > 0.0 ? std::sqrt(lim.a_lat_max / kmax) : kInf});
  const auto ramp_distance = [&](double v) { return 0.5 * (v_c + v) * RampDuration(v - v_c, lim); };
  if (ramp_distance(v_t) > exit_length) {
    if (v_t < v_c) {
      res.status = SpeedStatus::kInfeasible;
      res.check.worst = SpeedConstraint::kStopDistance;
      res.check.violation = ramp_distance(v_t) - exit_length;
      res.message = "exit too short to slow to the lateral limit by " +
                    std::to_string(res.check.violation) + " m";
      return res;
    }
    double lo = v_c, hi = v_t;  // highest target whose ramp fits
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (ramp_distance(mid) <= exit_length ? lo : hi) = mid;
    }
    v_t = lo;
  }
  res.target_speed = v_t;
  const double T = RampDuration(v_t - v_c, lim);
  const double d = ramp_distance(v_t);
  if (T > 0.0) res.plan.Append(FitQuintic(v_c, 0.0, d, T, v_t));
  if (exit_length - d > 1e-9 && v_t > 0.0) {
    Quintic cruise;
    cruise.a[1] = v_t;
    cruise.duration = (exit_length - d) / v_t;
    res.plan.Append(cruise);
  }
  // re-check every piece
  res.status = SpeedStatus::kOk;
  res.check.feasible = true;
  for (std::size_t k = 0; k < res.plan.pieces.size(); ++k) {
    const Quintic& q = res.plan.pieces[k];
    const double s0 = res.plan.s_start[k];
    const SpeedCheck c = CheckQuintic(
        q, PieceProblem(q, Slice(curvature, s0, s0 + q.Position(q.duration))), lim, true);
    if (!c.feasible) {
      res.status = SpeedStatus::kInfeasible;
      res.check = c;
      res.message = "exit piece " + std::to_string(k) + ": " + c.message;
      return res;
    }
  }
  res.message = "ramp to " + std::to_string(v_t) + " m/s";
  return res;
}

SpeedPlanResult PlanComfortableArrival(double v0, double a0, double distance, double v_end,
                                       const CurvatureTable& curvature, const SpeedLimits& lim,
                                       double max_duration) {
  SpeedPlanResult res;
  if (!std::isfinite(v0) || !std::isfinite(a0) || !std::isfinite(distance) || v0 < 0.0 ||
      distance < 0.0 || !(max_duration > 0.1) || !std::isfinite(v_end) || v_end < 0.0) {
    res.message = "invalid input: needs v0 >= 0, distance >= 0, v_end >= 0, max_duration > 0.1 s";
    res.check.worst = SpeedConstraint::kInput;
    return res;
  }
  if (v0 <= 1e-9 && std::abs(a0) <= 1e-9 && distance <= 1e-9 && v_end <= 1e-9) {
    Quintic still;
    still.duration = 0.1;
    res.plan.Append(still);
    res.status = SpeedStatus::kOk;
    res.check.feasible = true;
    res.message = "standing";
    return res;
  }
  // durations on a geometric grid; the feasible one with the least jerk integral, refined
  const int n = 48;
  const double t_min = 0.1;
  double best_T = -1.0, best_j = kInf, least_score = kInf, least_T = t_min;
  auto check_at = [&](double T) {
    const Quintic q = FitQuintic(v0, a0, distance, T, v_end);
    return CheckQuintic(q, PieceProblem(q, curvature), lim, false);
  };
  std::vector<double> grid(n);
  for (int i = 0; i < n; ++i) grid[i] = t_min * std::pow(max_duration / t_min, double(i) / (n - 1));
  int best_i = -1;
  for (int i = 0; i < n; ++i) {
    const double T = grid[i];
    const SpeedCheck c = check_at(T);
    if (c.feasible) {
      const double j = JerkIntegral(FitQuintic(v0, a0, distance, T, v_end));
      if (j < best_j) best_j = j, best_T = T, best_i = i;
    } else if (c.score < least_score) {
      least_score = c.score;
      least_T = T;
    }
  }
  if (best_T < 0.0) {
    const Quintic q = FitQuintic(v0, a0, distance, least_T, v_end);
    res.plan.Append(q);
    res.status = SpeedStatus::kInfeasible;
    res.check = CheckQuintic(q, PieceProblem(q, curvature), lim, true);
    res.message =
        (v_end > 0.0 ? "no comfortable slow-down to " + FormatFixed(v_end, 2) + " m/s within "
                     : std::string("no comfortable stop within ")) +
        std::to_string(distance) + " m: " + ToString(res.check.worst) + " (" + res.check.message +
        ")";
    return res;
  }
  // refine between the neighbours by golden section on the jerk integral (infeasible = +inf)
  {
    double a = grid[std::max(0, best_i - 1)], b = grid[std::min(n - 1, best_i + 1)];
    auto f = [&](double T) {
      return check_at(T).feasible ? JerkIntegral(FitQuintic(v0, a0, distance, T, v_end)) : kInf;
    };
    const double r = 0.5 * (std::sqrt(5.0) - 1.0);
    double c = b - r * (b - a), d = a + r * (b - a), fc = f(c), fd = f(d);
    for (int it = 0; it < 30; ++it) {
      if (fc < fd) {
        b = d, d = c, fd = fc, c = b - r * (b - a), fc = f(c);
      } else {
        a = c, c = d, fc = fd, d = a + r * (b - a), fd = f(d);
      }
    }
    const double T = fc < fd ? c : d;
    if (std::min(fc, fd) < best_j) best_T = T;
  }
  const Quintic q = FitQuintic(v0, a0, distance, best_T, v_end);
  res.plan.Append(q);
  res.check = CheckQuintic(q, PieceProblem(q, curvature), lim, true);
  res.status = res.check.feasible ? SpeedStatus::kOk : SpeedStatus::kInfeasible;
  res.message = !res.check.feasible ? res.check.message
                : v_end > 0.0       ? "slow to " + FormatFixed(v_end, 2) + " m/s in " +
                                    FormatFixed(best_T, 2) + " s"
                              : "stop in " + std::to_string(best_T) + " s";
  return res;
}

SpeedPlanResult PlanComfortableStop(double v0, double a0, double stop_distance,
                                    const CurvatureTable& curvature, const SpeedLimits& lim,
                                    double max_duration) {
  return PlanComfortableArrival(v0, a0, stop_distance, 0.0, curvature, lim, max_duration);
}

Trajectory SampleTrajectory(const SpeedPlan& plan, const Path& path, double t0, double dt,
                            double hold) {
  return SampleAlongPath(path, t0, t0 + plan.duration() + hold, dt,
                         [&plan](double t) { return plan.At(t); });
}

}  // namespace turnlab::planner
