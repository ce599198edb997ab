// The fastest comfortable speed profile along a path (docs/design.md, ICMP step 6, "speed to
// D"): from (v_0, a_0) over `length` metres, constant-jerk pieces of 0.1 s (speed and
// acceleration continuous) under the envelope
//   v_lim(s) = min(v_free, sqrt(f_lat a_lat,max / kappa(s))),
//   v_env(s) = min(v_lim(s), ahead of each drop of v_lim: the brake at b = f_brake |a_min|
//              (f_brake = 0.75 unless the caller asks for another share)
//              that meets the drop's speed with the brake released at the jerk share),
// so the car brakes late for a curve, meets it at its speed rather than still braking into it,
// and accelerates out to the free speed. Each piece takes the largest jerk of a grid after
// which the comfortable brake (jerk down to -b, then -b) still keeps the speed under v_env: the
// state is then one from which some motion stays within the limits. The profile is re-checked:
// speed, acceleration and the lateral bound v^2 |kappa| <= a_lat,max on a 0.05 s grid.
//
// The ICMP uses it for the motion after P_c (the exit, from the quintic's end speed with
// s''(T_e) = 0), as one more candidate profile in cost order for the whole motion to D, and
// to clear a zone along the previous plan's path.
#pragma once

#include "planner/icmp/quintic_speed.h"

namespace turnlab::planner {

/// f_brake: the share of |a_min| the profile brakes at ahead of a curve.
inline constexpr double kComfortBrakeShare = 0.75;

/// The fastest comfortable plan from (v0, a0) over `length` [m] along `curvature` (s from the
/// start, |kappa| [1/m]) up to `v_free` [m/s] within `limits`, braking ahead of curves at
/// `brake_share` of |a_min|. kOk with the plan, or kInfeasible (the failing bound in `check`,
/// e.g. a curve too close to brake for); kInvalidInput for a share outside (0, 1].
SpeedPlanResult PlanComfortProfile(double v0, double a0, double length,
                                   const CurvatureTable& curvature, double v_free,
                                   const SpeedLimits& limits,
                                   double brake_share = kComfortBrakeShare);

/// The first time [s] at which `plan` reaches station s (the plan's duration plus the cruise
/// beyond it when s lies past its end; infinity if it never does).
double TimeAtStation(const SpeedPlan& plan, double s);

/// int s'''^2 dt of `plan` over [0, t_end] (constant-jerk or quintic pieces alike).
double JerkIntegralUntil(const SpeedPlan& plan, double t_end);

}  // namespace turnlab::planner
