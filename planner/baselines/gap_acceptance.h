// The gap-acceptance baseline (docs/design.md, "Baselines"): go when the time gap to the next
// oncoming arrival at the conflict zone is at least the critical gap (HCM permitted left turn,
// 4.5 s), else wait at the hold point in the turning box; then turn along the nominal path.
#pragma once

#include <string_view>

#include "common/fields.h"
#include "planner/planner.h"
#include "planner/station_tracker.h"

namespace turnlab::planner {

struct GapAcceptanceOptions {
  double critical_gap_s = 4.5;          // [s] HCM critical gap for a permitted left turn
  double go_hysteresis_s = 1.0;         // [s] a GO already taken stands while gap > critical - this
  double hold_margin_m = 0.5;           // [m] footprint stays this short of the first zone
  double approach_speed_mps = 10.0;     // [m/s] speed toward the intersection
  double turn_speed_mps = 7.0;          // [m/s] cruise through the turn (capped by lateral accel)
  double accel_mps2 = 1.5;              // [m/s^2] comfortable acceleration
  double decel_mps2 = 2.0;              // [m/s^2] comfortable deceleration
  double max_lateral_accel_mps2 = 2.5;  // [m/s^2]
  double horizon_s = 10.0;              // [s] length of the planned trajectory

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"critical_gap_s", "s", "critical gap to the next oncoming arrival",
                Range{0.0, 20.0, true, false}},
      critical_gap_s);
    v(FieldInfo{"go_hysteresis_s", "s",
                "a GO taken stands while the gap exceeds critical less this",
                Range::Closed(0.0, 10.0)},
      go_hysteresis_s);
    v(FieldInfo{"hold_margin_m", "m", "hold short of the first conflict zone by",
                Range::Closed(0.0, 10.0)},
      hold_margin_m);
    v(FieldInfo{"approach_speed_mps", "m/s", "speed toward the intersection",
                Range{0.0, 30.0, true, false}},
      approach_speed_mps);
    v(FieldInfo{"turn_speed_mps", "m/s", "cruise speed through the turn",
                Range{0.0, 20.0, true, false}},
      turn_speed_mps);
    v(FieldInfo{"accel_mps2", "m/s^2", "comfortable acceleration", Range{0.0, 10.0, true, false}},
      accel_mps2);
    v(FieldInfo{"decel_mps2", "m/s^2", "comfortable deceleration", Range{0.0, 10.0, true, false}},
      decel_mps2);
    v(FieldInfo{"max_lateral_accel_mps2", "m/s^2", "lateral acceleration limit",
                Range{0.0, 10.0, true, false}},
      max_lateral_accel_mps2);
    v(FieldInfo{"horizon_s", "s", "planned trajectory length", Range::Closed(1.0, 60.0)},
      horizon_s);
  }
};

class GapAcceptancePlanner final : public Planner {
 public:
  GapAcceptancePlanner(const world::Intersection& intersection,
                       const GapAcceptanceOptions& options);
  std::string_view name() const override { return "gap"; }
  PlanResult Plan(const PlanningSnapshot& snapshot) override;

  /// The smallest time gap [s] from the ego's arrival at the hold point to an oncoming arrival
  /// at its conflict zone, over vehicles that have not cleared their zone (infinity if none).
  double SmallestGap(const PlanningSnapshot& snapshot, double t_at_hold) const;

 private:
  const world::Intersection& intersection_;
  GapAcceptanceOptions options_;
  StationTracker station_;  // the ego station, cycle after cycle
  bool go_ = false;         // the last decision was GO
  bool committed_ = false;  // GO taken and the hold point passed: never stop in a lane
};

}  // namespace turnlab::planner
