// The Intelligent Driver Model (Treiber, Hennecke, Helbing 2000) with the defaults of
// docs/design.md, "World".
#pragma once

#include <limits>

#include "common/fields.h"

namespace turnlab::world {

struct IdmParams {
  double desired_speed_mps = 13.9;  // v0 [m/s]
  double time_headway_s = 1.5;      // T [s]
  double max_accel_mps2 = 1.0;      // a [m/s^2]
  double comfort_decel_mps2 = 1.5;  // b [m/s^2]
  double min_gap_m = 2.0;           // s0 [m]
  double exponent = 4.0;            // delta [-]
  double max_decel_mps2 = 8.0;      // [m/s^2] physical limit the deceleration is clamped at

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"desired_speed_mps", "m/s", "IDM desired speed v0", Range::Closed(2.0, 40.0)},
      desired_speed_mps);
    v(FieldInfo{"time_headway_s", "s", "IDM safe time headway T", Range{0.0, 10.0, true, false}},
      time_headway_s);
    v(FieldInfo{"max_accel_mps2", "m/s^2", "IDM maximum acceleration a",
                Range{0.0, 10.0, true, false}},
      max_accel_mps2);
    v(FieldInfo{"comfort_decel_mps2", "m/s^2", "IDM comfortable deceleration b",
                Range{0.0, 10.0, true, false}},
      comfort_decel_mps2);
    v(FieldInfo{"min_gap_m", "m", "IDM standstill gap s0", Range::Closed(0.0, 20.0)}, min_gap_m);
    v(FieldInfo{"exponent", "", "IDM acceleration exponent delta", Range{0.0, 10.0, true, false}},
      exponent);
    v(FieldInfo{"max_decel_mps2", "m/s^2", "physical deceleration limit",
                Range{0.0, 15.0, true, false}},
      max_decel_mps2);
  }
};

inline constexpr double kNoLeader = std::numeric_limits<double>::infinity();

/// IDM acceleration [m/s^2] of a vehicle at speed v [m/s] with desired speed v0 [m/s], behind a
/// leader at bumper-to-bumper gap [m] moving at leader_speed [m/s] (gap = kNoLeader for a free
/// road). Clamped below at -max_decel_mps2. A non-positive gap gives the full deceleration.
double IdmAcceleration(double v, double v0, double gap, double leader_speed, const IdmParams& p);

}  // namespace turnlab::world
