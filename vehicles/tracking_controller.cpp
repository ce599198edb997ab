#include "vehicles/tracking_controller.h"

#include <algorithm>
#include <cmath>

#include "common/angles.h"

namespace turnlab::vehicles {

TrackingController::TrackingController(const ControllerParams& cp, const VehicleParams& vp)
    : cp_(cp), vp_(vp) {}

void TrackingController::Reset() {
  speed_integral_ = 0.0;
  last_s_ = 0.0;
  last_path_ = nullptr;
  last_path_size_ = 0;
  errors_ = {};
}

Controls TrackingController::Compute(const Trajectory& ref, const VehicleState& current,
                                     double dt) {
  const Path& path = ref.path;
  const double v = std::max(0.0, current.speed);

  // projection of the rear axle, near the previous foot point when the path is the same
  const bool same_path =
      last_path_ == path.points().data() && last_path_size_ == path.points().size();
  const double window = 2.0 + 2.0 * v * dt;
  const PathProjection proj =
      same_path ? path.Project(current.position, last_s_ - window, last_s_ + window)
                : path.Project(current.position);
  last_path_ = path.points().data();
  last_path_size_ = path.points().size();
  last_s_ = proj.s;

  // errors; the cross-track error is the component normal to the path (also past its ends)
  errors_.lateral = Cross(Heading(proj.heading), current.position - proj.foot);
  errors_.heading = AngleDiff(current.yaw, proj.heading);
  const TrajectoryPoint r = ref.At(current.t);
  errors_.station = r.s - proj.s;
  errors_.speed = r.speed - v;

  // lateral: linearised pure pursuit with curvature feed-forward (header comment)
  const double l = std::max(cp_.lookahead_min_m, v * cp_.lookahead_time_s);
  const double kappa = path.CurvatureAt(proj.s + v * cp_.curvature_preview_s) -
                       cp_.heading_gain * 2.0 * errors_.heading / l -
                       cp_.lateral_gain * 2.0 * errors_.lateral / (l * l);
  Controls u;
  u.steer = std::clamp(std::atan(vp_.wheelbase_m * kappa), -vp_.max_steer_rad, vp_.max_steer_rad);

  // longitudinal: feed-forward + PID on speed + P on station
  const bool stand_still =
      r.speed < cp_.stop_speed_mps && r.accel <= 0.0 && errors_.station < cp_.stop_station_tol_m;
  const double station_term =
      cp_.station_kp *
      std::clamp(errors_.station, -cp_.station_error_limit_m, cp_.station_error_limit_m);
  const double base = cp_.accel_feedforward * r.accel + cp_.speed_kp * errors_.speed + station_term;
  if (stand_still) {
    speed_integral_ = 0.0;
  } else {
    // conditional integration (anti-windup): not while the command saturates the same way
    const double a_now = base + cp_.speed_ki * speed_integral_;
    const bool saturated = (a_now >= vp_.max_accel_mps2 && errors_.speed > 0.0) ||
                           (a_now <= -vp_.max_decel_mps2 && errors_.speed < 0.0);
    if (!saturated) {
      speed_integral_ = std::clamp(speed_integral_ + errors_.speed * dt,
                                   -cp_.speed_integral_limit_m, cp_.speed_integral_limit_m);
    }
  }
  double a = base + cp_.speed_ki * speed_integral_;
  if (stand_still) a = std::min(a, -cp_.hold_decel_mps2);
  u.accel = std::clamp(a, -vp_.max_decel_mps2, vp_.max_accel_mps2);
  return u;
}

}  // namespace turnlab::vehicles
