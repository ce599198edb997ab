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
constexpr double kBrakeShare = 0.75;    // f_brake: braking ahead of a curve at 75 % of |a_min|
constexpr double kAccelShare = 0.9;     // acceleration toward the envelope at most 90 % of a_max
constexpr double kResponse = 0.8;       // [s] t_resp: speed error closed in about this time
constexpr double kJerkShare = 0.5;      // jerk at most half the bounds (eq. 16.a weighs jerk^2)
constexpr double kAccelLag = 0.5;       // [s] the acceleration follows a_des with this lag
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
                                   const SpeedLimits& lim) {
  SpeedPlanResult res;
  if (!std::isfinite(v0) || !std::isfinite(a0) || !std::isfinite(length) || v0 < 0.0 ||
      length <= 0.0 || !(v_free > 0.0)) {
    res.message = "invalid input: needs v0 >= 0, length > 0, v_free > 0";
    res.check.worst = SpeedConstraint::kInput;
    return res;
  }
  v_free = std::min(v_free, lim.v_max);
  // the envelope: the curvature limit, braked ahead at b
  const double b = kBrakeShare * -lim.a_min;
  const int n = std::max(1, static_cast<int>(std::ceil(length / kEnvelopeDs)));
  const double ds = length / n;
  std::vector<double> env(n + 1);
  for (int i = 0; i <= n; ++i) {
    const double kappa = curvature.BoundOver(std::max(0.0, (i - 0.5) * ds), (i + 0.5) * ds);
    env[i] =
        kappa > 1e-9 ? std::min(v_free, std::sqrt(kLateralShare * lim.a_lat_max / kappa)) : v_free;
  }
  for (int i = n - 1; i >= 0; --i) {
    env[i] = std::min(env[i], std::sqrt(env[i + 1] * env[i + 1] + 2.0 * b * ds));
  }
  const auto envelope_at = [&](double s) {
    if (s >= length) return env[n];
    const double u = std::max(s, 0.0) / ds;
    const int i = std::min(static_cast<int>(u), n - 1);
    return env[i] + (env[i + 1] - env[i]) * (u - i);
  };

  // constant-jerk pieces tracking the envelope
  const double j_up = kJerkShare * lim.jerk_max, j_down = -kJerkShare * lim.jerk_min;
  const double a_hi = kAccelShare * lim.a_max, a_lo = lim.a_min;
  double s = 0.0, v = v0, a = std::clamp(a0, lim.a_min, lim.a_max);
  while (s < length && res.plan.duration() < kMaxDuration) {
    // look ahead by the time the jerk limit needs to turn the acceleration round to -b
    const double t_look = std::max(0.3, (a + b) / j_down + kAccelLag);
    const double s_look = s + v * t_look;
    const double v_goal = std::min(envelope_at(s), envelope_at(s_look));
    // feed-forward: the envelope's own acceleration v dv/ds there (-b along a braking curve)
    const double slope = (envelope_at(s_look + 0.5 * ds) - envelope_at(s_look - 0.5 * ds)) / ds;
    // (braking only, and faded in as the speed comes within b t_resp of the envelope)
    const double near = std::clamp(1.0 - (v_goal - v) / (b * kResponse), 0.0, 1.0);
    const double a_ff = near * std::min(0.0, v_goal * slope);
    const double a_des = std::clamp(a_ff + (v_goal - v) / kResponse, a_lo, a_hi);
    double j = std::clamp((a_des - a) / std::max(kAccelLag, kPiece), -j_down, j_up);
    // never reverse: a piece that would end below standstill ends at it
    if (v + a * kPiece + 0.5 * j * kPiece * kPiece < 0.0) {
      j = std::clamp(-2.0 * (v + a * kPiece) / (kPiece * kPiece), -j_down, j_up);
    }
    Quintic q;
    q.a = {0.0, v, 0.5 * a, j / 6.0, 0.0, 0.0};
    q.duration = kPiece;
    res.plan.Append(q);
    s += q.Position(kPiece);
    v = std::max(0.0, q.Speed(kPiece));
    a = q.Accel(kPiece);
    if (v <= 1e-6 && a <= 0.0 && v_goal <= 1e-6) break;
  }
  if (s < length) {
    res.status = SpeedStatus::kInfeasible;
    res.check.worst = SpeedConstraint::kSpeedMin;
    res.message = "the profile stalls " + FormatFixed(length - s, 2) + " m short of the end";
    return res;
  }
  // re-check: speed, acceleration and the lateral bound on a 0.05 s grid
  res.status = SpeedStatus::kOk;
  res.check.feasible = true;
  const double dt = std::min(lim.lateral_dt, 0.05);
  for (double t = 0.0; t <= res.plan.duration() + 1e-9; t += dt) {
    const MotionSample m = res.plan.At(t);
    const double lat = m.v * m.v * curvature.BoundAt(m.s);
    SpeedConstraint worst = SpeedConstraint::kNone;
    double violation = 0.0;
    if (lat > lim.a_lat_max + 1e-6) {
      worst = SpeedConstraint::kLateral, violation = lat - lim.a_lat_max;
    } else if (m.v > lim.v_max + 1e-6) {
      worst = SpeedConstraint::kSpeedMax, violation = m.v - lim.v_max;
    } else if (m.a < lim.a_min - 1e-6 || m.a > lim.a_max + 1e-6) {
      worst = m.a < lim.a_min ? SpeedConstraint::kAccelMin : SpeedConstraint::kAccelMax;
      violation = m.a < lim.a_min ? lim.a_min - m.a : m.a - lim.a_max;
    }
    if (worst != SpeedConstraint::kNone) {
      res.status = SpeedStatus::kInfeasible;
      res.check.feasible = false;
      res.check.worst = worst;
      res.check.violation = violation;
      res.check.time = t;
      res.message = std::string(ToString(worst)) + " exceeded by " + FormatG(violation, 3) +
                    " at t = " + FormatFixed(t, 2) + " s";
      return res;
    }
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
