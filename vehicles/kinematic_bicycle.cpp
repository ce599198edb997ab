#include "vehicles/kinematic_bicycle.h"

#include <algorithm>
#include <cmath>

#include "common/angles.h"

namespace turnlab::vehicles {
namespace {

// Distance covered in time t from speed v0 under constant acceleration a, stopping at v = 0.
double DistanceAt(double v0, double a, double t) {
  if (a < 0.0 && v0 + a * t < 0.0) return v0 > 0.0 ? -v0 * v0 / (2.0 * a) : 0.0;
  return v0 * t + 0.5 * a * t * t;
}

double SpeedAt(double v0, double a, double t) { return std::max(0.0, v0 + a * t); }

// Exact motion along the arc of curvature k over the distance ds from `pose`.
void AdvanceAlongArc(double k, double ds, Vec2& pos, double& yaw) {
  const double dyaw = k * ds;
  if (std::abs(dyaw) < 1e-9) {
    // second-order expansion of the arc for a (near) straight step
    pos += Heading(yaw + 0.5 * dyaw) * ds;
  } else {
    pos += Vec2{std::sin(yaw + dyaw) - std::sin(yaw), std::cos(yaw) - std::cos(yaw + dyaw)} / k;
  }
  yaw += dyaw;
}

}  // namespace

VehicleState StepKinematicBicycle(const VehicleState& s, const Controls& u, const VehicleParams& p,
                                  double dt) {
  const double L = p.wheelbase_m;
  const double a = std::clamp(u.accel, -p.max_decel_mps2, p.max_accel_mps2);
  const double v0 = std::max(0.0, s.speed);
  const double d0 = std::clamp(s.steer, -p.max_steer_rad, p.max_steer_rad);
  const double d_target = std::clamp(u.steer, -p.max_steer_rad, p.max_steer_rad);
  const double rate = p.max_steer_rate_radps;
  // steering ramps at +-rate until it reaches the target, then holds
  const double t_ramp = std::min(dt, std::abs(d_target - d0) / rate);
  const double ramp_sign = d_target >= d0 ? 1.0 : -1.0;

  Vec2 pos = s.position;
  double yaw = s.yaw;

  // ramp part: RK4 in time on (x, y, yaw) with delta(t) linear and v(t) piecewise linear
  if (t_ramp > 0.0) {
    const int n = std::max(1, static_cast<int>(std::ceil(t_ramp / 0.02)));
    const double h = t_ramp / n;
    auto deriv = [&](double t, double th, Vec2& dp, double& dth) {
      const double v = SpeedAt(v0, a, t);
      const double delta = d0 + ramp_sign * rate * t;
      dp = Heading(th) * v;
      dth = v * std::tan(delta) / L;
    };
    for (int i = 0; i < n; ++i) {
      const double t = i * h;
      Vec2 p1, p2, p3, p4;
      double y1, y2, y3, y4;
      deriv(t, yaw, p1, y1);
      deriv(t + 0.5 * h, yaw + 0.5 * h * y1, p2, y2);
      deriv(t + 0.5 * h, yaw + 0.5 * h * y2, p3, y3);
      deriv(t + h, yaw + h * y3, p4, y4);
      pos += (p1 + 2.0 * p2 + 2.0 * p3 + p4) * (h / 6.0);
      yaw += (y1 + 2.0 * y2 + 2.0 * y3 + y4) * (h / 6.0);
    }
  }
  const double d1 = t_ramp < dt ? d_target : d0 + ramp_sign * rate * t_ramp;

  // constant-steering part: exact arc over the distance covered
  if (t_ramp < dt) {
    const double ds = DistanceAt(v0, a, dt) - DistanceAt(v0, a, t_ramp);
    AdvanceAlongArc(std::tan(d1) / L, ds, pos, yaw);
  }

  VehicleState out;
  out.t = s.t + dt;
  out.position = pos;
  out.yaw = WrapAngle(yaw);
  out.speed = SpeedAt(v0, a, dt);
  out.accel = out.speed > 0.0 || a > 0.0 ? a : 0.0;
  out.steer = d1;
  out.yaw_rate = out.speed * std::tan(d1) / L;
  return out;
}

}  // namespace turnlab::vehicles
