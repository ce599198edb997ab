#include "planner/gap_acceptance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "planner/piecewise_profile.h"

namespace turnlab::planner {

std::string_view ToString(PlanDecision d) { return d == PlanDecision::kGo ? "go" : "yield"; }

GapAcceptancePlanner::GapAcceptancePlanner(const world::Intersection& intersection,
                                           const GapAcceptanceOptions& options)
    : intersection_(intersection), options_(options) {
  const double kappa = std::max(intersection.nominal_path().MaxAbsCurvature(), 1e-6);
  turn_speed_ =
      std::min(options.turn_speed_mps, std::sqrt(options.max_lateral_accel_mps2 / kappa));
}

double GapAcceptancePlanner::SmallestGap(const PlanningSnapshot& snapshot,
                                         double t_at_hold) const {
  double gap = std::numeric_limits<double>::infinity();
  const auto& lanes = intersection_.oncoming_lanes();
  for (const auto& v : snapshot.vehicles) {
    const world::OncomingLane& lane = lanes[v.lane];
    if (v.s - v.box.length > lane.zone_out_s) continue;  // cleared its zone
    const double to_zone = lane.zone_in_s - v.s;
    const double arrival = to_zone <= 0.0 ? 0.0
                           : v.state.speed > 0.1 ? to_zone / v.state.speed
                                                 : std::numeric_limits<double>::infinity();
    gap = std::min(gap, arrival - t_at_hold);
  }
  return gap;
}

PlanResult GapAcceptancePlanner::Plan(const PlanningSnapshot& snapshot) {
  const Path& path = intersection_.nominal_path();
  const double s_lo = last_s_ < 0.0 ? -1e300 : last_s_ - 5.0;
  const double s_hi = last_s_ < 0.0 ? 1e300 : last_s_ + 20.0;
  const double s = path.Project(snapshot.ego.position, s_lo, s_hi).s;
  last_s_ = s;
  const double v = std::max(snapshot.ego.speed, 0.0);
  const double hold = intersection_.hold_s(options_.hold_margin_m);

  PlanResult result;
  // time to reach the hold point on the stop profile (0 once there)
  const PiecewiseProfile stop =
      StopAt(s, v, hold, options_.approach_speed_mps, options_.accel_mps2, options_.decel_mps2);
  double t_at_hold = 0.0;
  if (s < hold - 0.3) {
    t_at_hold = stop.duration();
    for (double tau = 0.0; tau < stop.duration(); tau += 0.1) {
      if (stop.At(tau).s >= hold - 0.3) {
        t_at_hold = tau;
        break;
      }
    }
  }
  const double gap = SmallestGap(snapshot, t_at_hold);
  const bool accept = gap >= options_.critical_gap_s;
  if (committed_ || accept) {
    if (s >= hold - 0.5) committed_ = true;
    result.decision = PlanDecision::kGo;
    const PiecewiseProfile go =
        ReachSpeed(s, v, turn_speed_, options_.accel_mps2, options_.decel_mps2);
    result.trajectory = SampleProfile(path, go, snapshot.t, options_.horizon_s);
    result.message = committed_ ? "committed" : "gap accepted";
  } else {
    result.decision = PlanDecision::kYield;
    result.trajectory = SampleProfile(path, stop, snapshot.t, options_.horizon_s);
    result.message = "gap rejected";
  }
  CandidateRecord record;
  record.t_e = gap;  // the smallest gap, for the plan log
  record.feasible = accept;
  record.reason = accept ? "" : "gap below critical gap";
  result.candidates.push_back(record);
  return result;
}

}  // namespace turnlab::planner
