#include "planner/piecewise_profile.h"

#include <algorithm>
#include <cmath>

namespace turnlab::planner {

void PiecewiseProfile::Add(double duration, double accel) {
  if (duration <= 0.0) return;
  const MotionSample end = At(this->duration());
  pieces_.push_back({this->duration(), duration, end.s, end.v, accel});
}

double PiecewiseProfile::duration() const {
  return pieces_.empty() ? 0.0 : pieces_.back().t0 + pieces_.back().duration;
}

MotionSample PiecewiseProfile::At(double tau) const {
  if (pieces_.empty() || tau <= 0.0) {
    return {s0_, v0_, pieces_.empty() ? 0.0 : pieces_.front().accel, 0.0};
  }
  auto it = std::upper_bound(pieces_.begin(), pieces_.end(), tau,
                             [](double t, const Piece& p) { return t < p.t0; });
  const Piece& p = *(it - 1);
  // the last piece goes on for ever: its acceleration holds (a final hold piece has a = 0)
  const double dt = it == pieces_.end() ? tau - p.t0 : std::min(tau - p.t0, p.duration);
  double a = p.accel;
  double v = p.v0 + a * dt;
  double s;
  if (v < 0.0) {  // stopped inside this piece
    s = p.s0 + p.v0 * p.v0 / (-2.0 * a);
    v = 0.0;
    a = 0.0;
  } else {
    s = p.s0 + p.v0 * dt + 0.5 * a * dt * dt;
  }
  return {s, v, a, 0.0};
}

PiecewiseProfile StopAt(double s0, double v0, double s_stop, double v_cruise, double accel,
                        double decel) {
  PiecewiseProfile prof(s0, v0);
  const double dist = s_stop - s0;
  if (dist <= 0.05) {
    if (v0 > 0.0) prof.Add(v0 / decel, -decel);  // overshoot: stop as soon as comfortable
    prof.Add(1.0, 0.0);
    return prof;
  }
  const double comfortable = v0 * v0 / (2.0 * decel);
  if (comfortable >= dist) {
    const double need = v0 * v0 / (2.0 * dist);  // brake harder to stop on the line
    prof.Add(v0 / need, -need);
    prof.Add(1.0, 0.0);
    return prof;
  }
  // peak speed v_p reachable before braking: v_p^2 = (2 dist + v0^2 / a) / (1/a + 1/d)
  const double v_peak_sq = (2.0 * dist + v0 * v0 / accel) / (1.0 / accel + 1.0 / decel);
  const double v_peak = std::min(std::sqrt(std::max(v_peak_sq, 0.0)), std::max(v_cruise, v0));
  double travelled = 0.0;
  if (v_peak > v0) {
    const double t_up = (v_peak - v0) / accel;
    prof.Add(t_up, accel);
    travelled += v0 * t_up + 0.5 * accel * t_up * t_up;
  }
  const double v_top = std::max(v_peak, v0);
  const double brake_dist = v_top * v_top / (2.0 * decel);
  const double cruise = dist - travelled - brake_dist;
  if (cruise > 0.0 && v_top > 0.0) prof.Add(cruise / v_top, 0.0);
  if (v_top > 0.0) {
    const double d_eff = v_top * v_top / (2.0 * std::max(dist - travelled - std::max(cruise, 0.0),
                                                         1e-6));
    prof.Add(v_top / d_eff, -d_eff);
  }
  prof.Add(1.0, 0.0);
  return prof;
}

PiecewiseProfile ReachSpeed(double s0, double v0, double v_target, double accel, double decel) {
  PiecewiseProfile prof(s0, v0);
  if (v_target > v0) {
    prof.Add((v_target - v0) / accel, accel);
  } else if (v_target < v0) {
    prof.Add((v0 - v_target) / decel, -decel);
  }
  prof.Add(1.0, 0.0);
  return prof;
}

Trajectory SampleProfile(const Path& path, const PiecewiseProfile& profile, double t0,
                         double horizon, double dt) {
  return SampleAlongPath(path, t0, t0 + horizon, dt,
                         [&profile](double tau) { return profile.At(tau); });
}

}  // namespace turnlab::planner
