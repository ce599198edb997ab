#include "common/trajectory.h"

#include <algorithm>
#include <limits>

#include "common/angles.h"

namespace turnlab {

TrajectoryPoint Trajectory::At(double t) const {
  if (points.empty()) return {};
  if (t <= points.front().t) {
    TrajectoryPoint p = points.front();
    p.t = t;
    return p;
  }
  if (t >= points.back().t) {
    TrajectoryPoint p = points.back();
    p.t = t;
    return p;
  }
  const auto it = std::upper_bound(points.begin(), points.end(), t,
                                   [](double v, const TrajectoryPoint& p) { return v < p.t; });
  const TrajectoryPoint& b = *it;
  const TrajectoryPoint& a = *(it - 1);
  const double dt = b.t - a.t;
  const double u = dt > 0.0 ? (t - a.t) / dt : 0.0;
  TrajectoryPoint p;
  p.t = t;
  p.s = a.s + (b.s - a.s) * u;
  p.position = a.position + (b.position - a.position) * u;
  p.yaw = a.yaw + AngleDiff(b.yaw, a.yaw) * u;
  p.curvature = a.curvature + (b.curvature - a.curvature) * u;
  p.speed = a.speed + (b.speed - a.speed) * u;
  p.accel = a.accel + (b.accel - a.accel) * u;
  p.jerk = a.jerk + (b.jerk - a.jerk) * u;
  return p;
}

double Trajectory::TimeAtStation(double s) const {
  const auto& p = points;
  if (p.empty()) return std::numeric_limits<double>::infinity();
  if (p.front().s >= s) return p.front().t;
  for (std::size_t k = 1; k < p.size(); ++k) {
    if (p[k].s >= s) {
      const double f = (s - p[k - 1].s) / std::max(p[k].s - p[k - 1].s, 1e-12);
      return p[k - 1].t + f * (p[k].t - p[k - 1].t);
    }
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace turnlab
