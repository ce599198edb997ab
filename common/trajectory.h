// A timed trajectory: a geometric path plus samples of the motion along it. Times are absolute
// simulation times [s]; stations s [m] refer to `path`. Samples are increasing in time; between
// samples queries interpolate linearly, outside they hold the end values (the first sample
// before, the last after, with speed and acceleration of the last held as well).
#pragma once

#include <vector>

#include "common/path.h"
#include "common/vec2.h"

namespace turnlab {

struct TrajectoryPoint {
  double t = 0.0;          // [s]
  double s = 0.0;          // [m] station along the trajectory's path
  Vec2 position;           // [m]
  double yaw = 0.0;        // [rad]
  double curvature = 0.0;  // [1/m]
  double speed = 0.0;      // [m/s]
  double accel = 0.0;      // [m/s^2]
  double jerk = 0.0;       // [m/s^3]
};

struct Trajectory {
  Path path;                            // geometry the samples move along
  std::vector<TrajectoryPoint> points;  // increasing t

  bool empty() const { return points.empty(); }
  double start_time() const { return points.empty() ? 0.0 : points.front().t; }
  double end_time() const { return points.empty() ? 0.0 : points.back().t; }

  /// The state at time t [s] (see the header comment for interpolation and clamping).
  TrajectoryPoint At(double t) const;
  /// The time [s, absolute] at which the samples first reach station `s` [m], linear between
  /// samples; the first sample's time when it is already past `s`; +infinity when they never
  /// reach it (e.g. a plan that stops short of it).
  double TimeAtStation(double s) const;
};

/// Samples the motion s(t) given by `station_at` (returning s, v, a, jerk at t) along `path`
/// from t0 to t1 every dt, positions and headings taken from the path.
struct MotionSample {
  double s = 0.0, v = 0.0, a = 0.0, jerk = 0.0;
};
template <typename F>
Trajectory SampleAlongPath(const Path& path, double t0, double t1, double dt, F&& station_at) {
  Trajectory traj;
  traj.path = path;
  const int n = static_cast<int>((t1 - t0) / dt + 1e-9);
  for (int i = 0; i <= n + 1; ++i) {
    const double t = i <= n ? t0 + i * dt : t1;
    if (i == n + 1 && t - (t0 + n * dt) < 1e-9) break;
    const MotionSample m = station_at(t - t0);
    const PathPoint p = path.At(m.s);
    traj.points.push_back({t, m.s, p.position, p.heading, p.curvature, m.v, m.a, m.jerk});
  }
  return traj;
}

}  // namespace turnlab
