#include "planner/path_speed_profile.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace turnlab::planner {

Trajectory FastestAlongPath(const Path& path, double s0, double v0, const PathSpeedLimits& limits,
                            double t0, double horizon, std::optional<double> stop_s, double dt) {
  constexpr double kDs = 0.25;  // [m] station step of the passes
  const double s_end = std::min(path.length(), s0 + limits.max_speed * horizon + 1.0);
  const double s_last = stop_s ? std::min(*stop_s, s_end) : s_end;
  v0 = std::max(v0, 0.0);

  // stations and the curvature speed limit
  const int n = std::max(1, static_cast<int>(std::ceil((s_last - s0) / kDs)));
  std::vector<double> s(n + 1), v(n + 1);
  for (int i = 0; i <= n; ++i) {
    s[i] = s0 + (s_last - s0) * i / n;
    const double kappa = std::abs(path.CurvatureAt(s[i]));
    v[i] = kappa > 1e-9 ? std::min(limits.max_speed, std::sqrt(limits.max_lateral_accel / kappa))
                        : limits.max_speed;
  }
  if (stop_s && *stop_s <= s_end) v[n] = 0.0;
  if (s_last <= s0 + 1e-6) {  // at or past the stop: stand
    Trajectory traj;
    traj.path = path;
    const double stop_decel = std::max(limits.decel, v0 * v0 / 0.1);
    for (double t = 0.0; t <= horizon + 1e-9; t += dt) {
      const double vt = std::max(0.0, v0 - stop_decel * t);
      const double st = s0 + (v0 * v0 - vt * vt) / (2.0 * stop_decel);
      const PathPoint p = path.At(st);
      traj.points.push_back(
          {t0 + t, st, p.position, p.heading, p.curvature, vt, vt > 0.0 ? -stop_decel : 0.0, 0.0});
    }
    return traj;
  }
  const double ds = (s_last - s0) / n;
  // backward pass: every speed can be braked to the next within the comfortable deceleration;
  // when the start is too fast for it, brake with what the distance needs
  double decel = limits.decel;
  if (stop_s && *stop_s <= s_end) {
    decel = std::max(decel, v0 * v0 / (2.0 * std::max(s_last - s0, 0.05)));
  }
  for (int i = n - 1; i >= 0; --i) {
    v[i] = std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] + 2.0 * decel * ds));
  }
  // forward pass from the measured speed. A start above the limits cannot drop speed
  // instantly: it brakes down to them at `decel` (which, before a stop, is enough to stop).
  v[0] = v0;
  for (int i = 0; i < n; ++i) {
    v[i + 1] = std::min(v[i + 1], std::sqrt(v[i] * v[i] + 2.0 * limits.accel * ds));
    v[i + 1] = std::max(v[i + 1], std::sqrt(std::max(0.0, v[i] * v[i] - 2.0 * decel * ds)));
  }
  // time at each station
  std::vector<double> t(n + 1, 0.0);
  for (int i = 0; i < n; ++i) {
    const double vm = v[i] + v[i + 1];
    t[i + 1] = t[i] + (vm > 1e-9 ? 2.0 * ds / vm : 1e9);
  }
  // sample uniformly in time
  Trajectory traj;
  traj.path = path;
  int i = 0;
  for (double tau = 0.0; tau <= horizon + 1e-9; tau += dt) {
    while (i < n && t[i + 1] < tau) ++i;
    double st, vt, at;
    if (i >= n || t[i + 1] >= 1e8) {  // at the end of the stations (standing, or cruising on)
      const bool standing = v[std::min(i, n)] <= 1e-9 || i < n;
      st = s[std::min(i, n)] + (standing ? 0.0 : v[n] * (tau - t[n]));
      vt = standing ? 0.0 : v[n];
      at = 0.0;
    } else {
      const double seg = t[i + 1] - t[i];
      const double a = (v[i + 1] - v[i]) / seg;  // constant acceleration over the step
      const double tl = tau - t[i];
      st = s[i] + v[i] * tl + 0.5 * a * tl * tl;
      vt = v[i] + a * tl;
      at = a;
    }
    const PathPoint p = path.At(st);
    traj.points.push_back({t0 + tau, st, p.position, p.heading, p.curvature, vt, at, 0.0});
  }
  return traj;
}

double MinimumTime(const Path& path, double s0, double s1, double v0,
                   const PathSpeedLimits& limits) {
  constexpr double kDs = 0.05;  // [m]
  const int n = std::max(1, static_cast<int>(std::ceil((s1 - s0) / kDs)));
  const double ds = (s1 - s0) / n;
  std::vector<double> v(n + 1);
  for (int i = 0; i <= n; ++i) {
    const double kappa = std::abs(path.CurvatureAt(s0 + i * ds));
    v[i] = kappa > 1e-9 ? std::min(limits.max_speed, std::sqrt(limits.max_lateral_accel / kappa))
                        : limits.max_speed;
  }
  for (int i = n - 1; i >= 0; --i) {
    v[i] = std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] + 2.0 * limits.decel * ds));
  }
  v[0] = std::min(v[0], std::max(v0, 0.0));
  double t = 0.0;
  for (int i = 0; i < n; ++i) {
    v[i + 1] = std::min(v[i + 1], std::sqrt(v[i] * v[i] + 2.0 * limits.accel * ds));
    t += 2.0 * ds / std::max(v[i] + v[i + 1], 1e-9);
  }
  return t;
}

}  // namespace turnlab::planner
