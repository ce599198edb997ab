#include "planner/icmp/comfort_profile.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "common/format.h"

namespace turnlab::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPiece = 0.1;          // [s] constant-jerk pieces
constexpr double kEnvelopeDs = 0.25;    // [m] station grid of the envelope
constexpr double kLateralShare = 0.95;  // f_lat: the envelope keeps 5 % of a_lat,max in hand
constexpr double kAccelShare = 0.9;     // acceleration toward the envelope at most 90 % of a_max
constexpr double kJerkShare = 0.5;      // jerk at most half the bounds (eq. 16.a weighs jerk^2)
constexpr double kMaxDuration = 120;    // [s] a plan longer than this is not a crossing

// int_0^T (c0 + c1 t + c2 t^2)^2 dt
double SquareIntegral(double c0, double c1, double c2, double T) {
  const double T2 = T * T, T3 = T2 * T;
  return c0 * c0 * T + c0 * c1 * T2 + (c1 * c1 + 2.0 * c0 * c2) * T3 / 3.0 +
         c1 * c2 * T2 * T2 / 2.0 + c2 * c2 * T3 * T2 / 5.0;
}

}  // namespace

SpeedPlanResult PlanComfortProfile(double v0, double a0, double length,
                                   const CurvatureTable& curvature, double v_free,
                                   const SpeedLimits& lim, double brake_share) {
  SpeedPlanResult res;
  if (!std::isfinite(v0) || !std::isfinite(a0) || !std::isfinite(length) || v0 < 0.0 ||
      length <= 0.0 || !(v_free > 0.0) || !(brake_share > 0.0 && brake_share <= 1.0)) {
    res.message = "invalid input: needs v0 >= 0, length > 0, v_free > 0, brake share in (0, 1]";
    res.check.worst = SpeedConstraint::kInput;
    return res;
  }
  v_free = std::min(v_free, lim.v_max);
  // the curvature limit v_lim and the envelope: ahead of each drop of v_lim, the comfortable
  // brake that reaches it with the brake released (-b, then back to 0 at the jerk share), so
  // the car meets a curve at its speed instead of still braking into it
  const double b = brake_share * -lim.a_min;
  const double j_up = kJerkShare * lim.jerk_max, j_down = -kJerkShare * lim.jerk_min;
  const int n = std::max(1, static_cast<int>(std::ceil(length / kEnvelopeDs)));
  const double ds = length / n;
  std::vector<double> v_lim(n + 1);
  for (int i = 0; i <= n; ++i) {
    const double kappa = curvature.BoundOver(std::max(0.0, (i - 0.5) * ds), (i + 0.5) * ds);
    v_lim[i] =
        kappa > 1e-9 ? std::min(v_free, std::sqrt(kLateralShare * lim.a_lat_max / kappa)) : v_free;
  }
  std::vector<double> env = v_lim;
  const double t_release = b / j_up;
  for (int i = n; i >= 1; --i) {  // from the end, so a drop under a later one's curve is skipped
    if (!(v_lim[i] < v_lim[i - 1]) || env[i] < v_lim[i] - 1e-9) continue;
    const double vc = v_lim[i], si = i * ds;
    // backwards in time from the drop: the release (a from -b to 0), then -b
    double s_prev = si, v_prev = vc;
    for (int step = 1; step <= 8; ++step) {
      const double tau = t_release * step / 8;
      const double s_tau = si - (vc * tau + j_up * tau * tau * tau / 6.0);
      const double v_tau = vc + 0.5 * j_up * tau * tau;
      for (int k = static_cast<int>(std::ceil(std::max(s_tau, 0.0) / ds)); k * ds < s_prev; ++k) {
        const double u = (s_prev - k * ds) / std::max(s_prev - s_tau, 1e-9);
        env[k] = std::min(env[k], v_prev + (v_tau - v_prev) * u);
      }
      s_prev = s_tau, v_prev = v_tau;
    }
    for (int k = static_cast<int>(std::floor(s_prev / ds)); k >= 0; --k) {
      const double v = std::sqrt(v_prev * v_prev + 2.0 * b * (s_prev - k * ds));
      if (v >= v_free) break;
      env[k] = std::min(env[k], v);
    }
  }
  const auto envelope_at = [&](double s) {
    if (s >= length) return env[n];
    const double u = std::max(s, 0.0) / ds;
    const int i = std::min(static_cast<int>(u), n - 1);
    return env[i] + (env[i + 1] - env[i]) * (u - i);
  };

  // constant-jerk pieces: each the largest jerk of a grid after which the comfortable brake
  // still keeps the speed under the envelope (the fastest motion under the shares of the
  // bounds, with continuous acceleration)
  const double a_hi = kAccelShare * lim.a_max;
  // the lowest envelope from each station on: a car below it is safe from there
  std::vector<double> lowest_ahead = env;
  for (int i = n - 1; i >= 0; --i) lowest_ahead[i] = std::min(lowest_ahead[i], lowest_ahead[i + 1]);
  const auto lowest_at = [&](double s) {
    return lowest_ahead[std::min(static_cast<int>(std::max(s, 0.0) / ds), n)];
  };
  // the comfortable brake from (s, v, a): jerk -j_down to -b, then -b. It lowers the speed the
  // fastest, so a state from which it keeps v <= v_env is one from which some motion does; and
  // once at -b under the envelope it stays under it (the envelope falls at most at b), so only
  // the ramp to -b is walked (or less, when the car is under every envelope value ahead)
  const auto can_brake = [&](double s, double v, double a) {
    // easing off from a > 0 peaks at v + a^2 / 2 j_down: under every envelope value ahead, safe
    if (a > 0.0 && v + a * a / (2.0 * j_down) <= lowest_at(s)) return true;
    constexpr double kDt = 0.1;
    for (int k = 0; k < 200; ++k) {
      if (v > envelope_at(s) + 1e-6) return false;
      if (v <= 0.0 || (a <= 0.0 && v <= lowest_at(s)) || a <= -b + 1e-9) return true;
      const double j = a > -b ? -j_down : 0.0;
      const double h = j < 0.0 ? std::min(kDt, (a + b) / j_down) : kDt;
      s += v * h + 0.5 * a * h * h + j * h * h * h / 6.0;
      v += a * h + 0.5 * j * h * h;
      a += j * h;
    }
    return true;
  };
  constexpr int kGrid = 8;  // jerk levels from +j_up down to -j_down
  const double piece3 = std::pow(kPiece, 3);
  double s = 0.0, v = v0, a = std::clamp(a0, lim.a_min, lim.a_max);
  while (s < length && res.plan.duration() < kMaxDuration) {
    bool safe = false;
    double j = 0.0;
    for (int g = 0; g <= kGrid && !safe; ++g) {
      double jg = j_up - (j_up + j_down) * g / kGrid;
      jg = std::clamp(jg, (lim.a_min - a) / kPiece, (a_hi - a) / kPiece);  // stay within a
      const double v1 = v + a * kPiece + 0.5 * jg * kPiece * kPiece;
      if (v1 < 0.0) continue;
      const double s1 = s + v * kPiece + 0.5 * a * kPiece * kPiece + jg * piece3 / 6;
      if (can_brake(s1, v1, a + jg * kPiece)) j = jg, safe = true;
    }
    // nothing comfortable is safe: the hardest brake the bounds allow
    if (!safe) j = std::max(lim.jerk_min, (lim.a_min - a) / kPiece);
    // never reverse: a piece that would end below standstill ends at it
    if (v + a * kPiece + 0.5 * j * kPiece * kPiece < 0.0) {
      j = std::clamp(-2.0 * (v + a * kPiece) / (kPiece * kPiece), lim.jerk_min, lim.jerk_max);
    }
    Quintic q;
    q.a = {0.0, v, 0.5 * a, j / 6.0, 0.0, 0.0};
    q.duration = kPiece;
    res.plan.Append(q);
    s += q.Position(kPiece);
    v = std::max(0.0, q.Speed(kPiece));
    a = q.Accel(kPiece);
    if (v <= 1e-6 && a <= 0.0 && envelope_at(s) <= 1e-6) break;
  }
  if (s < length) {
    res.status = SpeedStatus::kInfeasible;
    res.check.worst = SpeedConstraint::kSpeedMin;
    res.message = "the profile stalls " + FormatFixed(length - s, 2) + " m short of the end";
    return res;
  }
  // re-check: speed, acceleration and the lateral bound on a 0.05 s grid (the samples of each
  // 0.1 s piece, and the end)
  res.status = SpeedStatus::kOk;
  res.check.feasible = true;
  const double dt = std::min(lim.lateral_dt, 0.05);
  const auto violates = [&](std::size_t k, double u) {
    const Quintic& piece = res.plan.pieces[k];
    const double sk = res.plan.s_start[k] + piece.Position(u);
    const double vk = piece.Speed(u), ak = piece.Accel(u);
    const double lat = vk * vk * curvature.BoundAt(sk);
    SpeedConstraint worst = SpeedConstraint::kNone;
    double violation = 0.0;
    if (lat > lim.a_lat_max + 1e-6) {
      worst = SpeedConstraint::kLateral, violation = lat - lim.a_lat_max;
    } else if (vk > lim.v_max + 1e-6) {
      worst = SpeedConstraint::kSpeedMax, violation = vk - lim.v_max;
    } else if (ak < lim.a_min - 1e-6 || ak > lim.a_max + 1e-6) {
      worst = ak < lim.a_min ? SpeedConstraint::kAccelMin : SpeedConstraint::kAccelMax;
      violation = ak < lim.a_min ? lim.a_min - ak : ak - lim.a_max;
    }
    if (worst == SpeedConstraint::kNone) return false;
    const double t = res.plan.t_start[k] + u;
    res.status = SpeedStatus::kInfeasible;
    res.check.feasible = false;
    res.check.worst = worst;
    res.check.violation = violation;
    res.check.time = t;
    res.message = std::string(ToString(worst)) + " exceeded by " + FormatG(violation, 3) +
                  " at t = " + FormatFixed(t, 2) + " s";
    return true;
  };
  for (std::size_t k = 0; k < res.plan.pieces.size(); ++k) {
    for (double u = 0.0; u < res.plan.pieces[k].duration - 1e-9; u += dt) {
      if (violates(k, u)) return res;
    }
  }
  if (!res.plan.pieces.empty() &&
      violates(res.plan.pieces.size() - 1, res.plan.pieces.back().duration)) {
    return res;
  }
  res.target_speed = v;
  res.message = "comfortable profile to " + FormatFixed(v, 2) + " m/s";
  return res;
}

double TimeAtStation(const SpeedPlan& plan, double s) {
  if (plan.pieces.empty()) return s <= 0.0 ? 0.0 : kInf;
  if (s <= 0.0) return 0.0;
  if (s >= plan.length()) {
    const double v = plan.pieces.back().Speed(plan.pieces.back().duration);
    return v > 1e-9 ? plan.duration() + (s - plan.length()) / v
                    : (s <= plan.length() + 1e-9 ? plan.duration() : kInf);
  }
  // the piece whose station range holds s (stations do not decrease), then bisection in it
  const auto it = std::upper_bound(plan.s_start.begin(), plan.s_start.end(), s);
  const std::size_t k = static_cast<std::size_t>(it - plan.s_start.begin()) - 1;
  const Quintic& q = plan.pieces[k];
  double lo = 0.0, hi = q.duration;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    (plan.s_start[k] + q.Position(mid) < s ? lo : hi) = mid;
  }
  return plan.t_start[k] + hi;
}

double JerkIntegralUntil(const SpeedPlan& plan, double t_end) {
  double sum = 0.0;
  for (std::size_t k = 0; k < plan.pieces.size() && plan.t_start[k] < t_end; ++k) {
    const Quintic& q = plan.pieces[k];
    const double T = std::min(q.duration, t_end - plan.t_start[k]);
    sum += SquareIntegral(6.0 * q.a[3], 24.0 * q.a[4], 60.0 * q.a[5], T);  // s''' = c0+c1 t+c2 t^2
  }
  return sum;
}

}  // namespace turnlab::planner
