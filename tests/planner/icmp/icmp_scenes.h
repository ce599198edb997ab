// Planning scenes the ICMP tests share: the default intersection and car with the nominal
// conflict model, the ego on the nominal path and oncoming vehicles arriving at their zones.
#pragma once

#include <cmath>

#include "planner/icmp/icmp_planner.h"
#include "world/intersection.h"

namespace turnlab::planner::testing {

struct IcmpScene {
  vehicles::VehicleParams vehicle;
  vehicles::ControllerParams controller;
  world::Intersection x{world::IntersectionParams{}, vehicle.box(), vehicle.rear_overhang_m};
  IcmpOptions options = [] {
    IcmpOptions o;
    o.conflict_model = ConflictModel::kNominal;
    return o;
  }();
};

/// A snapshot at `t` with the ego at station `s_ego` of the nominal path, at `speed`.
inline PlanningSnapshot EgoOnNominalPath(const IcmpScene& s, double t, double s_ego, double speed) {
  PlanningSnapshot snap;
  snap.t = t;
  const PathPoint p = s.x.nominal_path().At(s_ego);
  snap.ego.t = t;
  snap.ego.position = p.position;
  snap.ego.yaw = p.heading;
  snap.ego.speed = speed;
  return snap;
}

/// Vehicle `id` in oncoming lane `lane`, `arrival` seconds from its conflict zone at 12 m/s.
inline OncomingObservation Arriving(const IcmpScene& s, double t, int id, int lane,
                                    double arrival) {
  const world::OncomingLane& l = s.x.oncoming_lanes()[lane];
  OncomingObservation v;
  v.id = id;
  v.lane = lane;
  v.s = l.zone_in_s - 12.0 * arrival;
  v.box = VehicleBox{4.7, 1.85};
  v.state.t = t;
  v.state.position = l.PositionAt(v.s - v.box.length / 2.0);
  v.state.yaw = std::atan2(l.direction.y, l.direction.x);
  v.state.speed = 12.0;
  return v;
}

}  // namespace turnlab::planner::testing
