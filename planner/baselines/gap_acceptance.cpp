#include "planner/baselines/gap_acceptance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "planner/path_speed_profile.h"

namespace turnlab::planner {

GapAcceptancePlanner::GapAcceptancePlanner(const world::Intersection& intersection,
                                           const GapAcceptanceOptions& options)
    : intersection_(intersection), options_(options) {}

double GapAcceptancePlanner::SmallestGap(const PlanningSnapshot& snapshot, double t_at_hold) const {
  double gap = std::numeric_limits<double>::infinity();
  const auto& lanes = intersection_.oncoming_lanes();
  for (const auto& v : snapshot.vehicles) {
    const world::OncomingLane& lane = lanes[v.lane];
    if (v.s - v.box.length > lane.zone_out_s) continue;  // cleared its zone
    const double to_zone = lane.zone_in_s - v.s;
    const double arrival = to_zone <= 0.0        ? 0.0
                           : v.state.speed > 0.1 ? to_zone / v.state.speed
                                                 : std::numeric_limits<double>::infinity();
    gap = std::min(gap, arrival - t_at_hold);
  }
  return gap;
}

PlanResult GapAcceptancePlanner::Plan(const PlanningSnapshot& snapshot) {
  const Path& path = intersection_.nominal_path();
  const double s = station_.Update(path, snapshot.ego.position);
  const double v = std::max(snapshot.ego.speed, 0.0);
  const double hold = intersection_.hold_s(options_.hold_margin_m);
  const PathSpeedLimits limits{options_.approach_speed_mps, options_.max_lateral_accel_mps2,
                               options_.accel_mps2, options_.decel_mps2};
  PathSpeedLimits turn_limits = limits;
  turn_limits.max_speed = std::min(options_.approach_speed_mps, options_.turn_speed_mps);

  // the GO motion, and when it reaches the hold point (the classic gap is measured from there)
  Trajectory go = FastestAlongPath(path, s, v, turn_limits, snapshot.t, options_.horizon_s);
  double t_at_hold = 0.0;
  if (s < hold) {
    t_at_hold = options_.horizon_s;
    for (const auto& p : go.points) {
      if (p.s >= hold) {
        t_at_hold = p.t - snapshot.t;
        break;
      }
    }
  }
  const double gap = SmallestGap(snapshot, t_at_hold);
  const double needed = options_.critical_gap_s - (go_ ? options_.go_hysteresis_s : 0.0);
  go_ = committed_ || gap >= needed;
  if (go_ && s >= hold - 0.5) committed_ = true;

  PlanResult result;
  if (go_) {
    result.decision = PlanDecision::kGo;
    result.trajectory = std::move(go);
    result.message = committed_ ? "committed" : "gap accepted";
  } else {
    result.decision = PlanDecision::kYield;
    result.trajectory = FastestAlongPath(path, s, v, limits, snapshot.t, options_.horizon_s, hold);
    result.message = "gap rejected";
  }
  CandidateRecord record;
  record.t_e = gap;  // the smallest gap [s], for the plan log
  record.feasible = gap >= needed;
  record.reason = record.feasible ? "" : "gap below the critical gap";
  result.candidates.push_back(record);
  return result;
}

}  // namespace turnlab::planner
