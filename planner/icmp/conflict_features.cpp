#include "planner/icmp/conflict_features.h"

#include <cmath>
#include <limits>

#include "common/angles.h"

namespace turnlab::planner {

double ConflictFeatures::Get(std::string_view name) const {
  if (name == "v_l") return v_l;
  if (name == "b_l") return b_l;
  if (name == "dx") return dx;
  if (name == "dy") return dy;
  if (name == "v_s") return v_s;
  if (name == "d_f") return d_f;
  if (name == "v_f") return v_f;
  return std::numeric_limits<double>::quiet_NaN();
}

ConflictFeatures ComputeConflictFeatures(const VehicleState& ego, const OncomingObservation& v,
                                         const OncomingObservation* preceding,
                                         const world::Intersection& intersection) {
  const double approach = intersection.nominal_path().HeadingAt(0.0);
  const Vec2 h = Heading(approach);
  const world::OncomingLane& lane = intersection.oncoming_lanes()[v.lane];
  const Vec2 delta = lane.PositionAt(v.s) - ego.position;
  ConflictFeatures f;
  f.v_l = ego.speed;
  f.b_l = WrapAngle(ego.yaw - approach);
  f.dx = Dot(delta, h);
  f.dy = Dot(delta, Perp(h));
  f.v_s = v.state.speed;
  if (preceding != nullptr) {
    const double gap = preceding->s - preceding->box.length - v.s;
    if (gap <= kFollowerRange) {
      f.following = true;
      f.d_f = gap;
      f.v_f = preceding->state.speed;
    }
  }
  return f;
}

}  // namespace turnlab::planner
