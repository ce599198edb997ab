// Speed, acceleration, jerk and lateral-acceleration limits of a planned motion (the paper's
// eqs. 16.f-h plus the lateral bound), shared by the ICMP speed stage and the baselines.
#pragma once

#include "common/fields.h"

namespace turnlab::planner {

struct SpeedLimits {
  double v_max = 15.0;       // [m/s] speed bound (16.f), the lower bound is 0 (no reversing)
  double a_min = -3.0;       // [m/s^2] acceleration lower bound (16.g)
  double a_max = 2.0;        // [m/s^2] acceleration upper bound (16.g)
  double jerk_min = -4.0;    // [m/s^3] (16.h)
  double jerk_max = 4.0;     // [m/s^3] (16.h)
  double a_lat_max = 3.0;    // [m/s^2] lateral acceleration bound v^2 |kappa|
  double lateral_dt = 0.05;  // [s] time grid of the lateral check

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"v_max", "m/s", "speed bound", Range{0.0, 40.0, true, false}}, v_max);
    v(FieldInfo{"a_min", "m/s^2", "acceleration lower bound", Range{-15.0, 0.0, false, true}},
      a_min);
    v(FieldInfo{"a_max", "m/s^2", "acceleration upper bound", Range{0.0, 10.0, true, false}},
      a_max);
    v(FieldInfo{"jerk_min", "m/s^3", "jerk lower bound", Range{-50.0, 0.0, false, true}}, jerk_min);
    v(FieldInfo{"jerk_max", "m/s^3", "jerk upper bound", Range{0.0, 50.0, true, false}}, jerk_max);
    v(FieldInfo{"a_lat_max", "m/s^2", "lateral acceleration bound", Range{0.0, 10.0, true, false}},
      a_lat_max);
    v(FieldInfo{"lateral_dt", "s", "time grid of the lateral check", Range{0.0, 0.05, true, false}},
      lateral_dt);
  }
};

}  // namespace turnlab::planner
