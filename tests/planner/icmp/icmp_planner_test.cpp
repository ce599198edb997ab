// Decisions of the ICMP planner at the hold point (docs/design.md, ICMP steps 10-11): a car that
// has crept past the hold point, but not into a lane, stops at the zone's edge rather than crossing
// in front of an arriving vehicle.
#include "planner/icmp/icmp_planner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/planner/icmp/icmp_scenes.h"
#include "world/intersection.h"

namespace turnlab::planner {
namespace {

using HoldScene = testing::IcmpScene;

// The ego standing (or creeping at `speed`) `past` metres beyond the hold point, and one
// vehicle in lane 0 arriving at its conflict zone in `arrival` seconds at 12 m/s.
PlanningSnapshot AtHold(const HoldScene& s, double past, double speed, double arrival) {
  PlanningSnapshot snap =
      testing::EgoOnNominalPath(s, 10.0, s.x.hold_s(s.options.hold_margin_m) + past, speed);
  snap.vehicles.push_back(testing::Arriving(s, snap.t, 7, 0, arrival));
  return snap;
}

TEST(IcmpPlanner, CreptPastTheHoldPointItStopsShortOfTheLaneInsteadOfCrossing) {
  const HoldScene s;
  IcmpPlanner planner(s.x, s.vehicle, s.controller, s.options, ConflictModels{});
  // 0.3 m past the hold point (its margin is 0.5 m): still out of the lane, creeping
  const PlanningSnapshot snap = AtHold(s, 0.3, 0.02, 1.5);
  const PlanResult r = planner.Plan(snap);
  ASSERT_FALSE(r.trajectory.empty());
  // it stays short of the lane until the vehicle has passed it (a 4.6 m car at 12 m/s through
  // a 3.5 m lane: 0.7 s) and t_PET after: a stop, or a start that waits for it
  const double zone_edge = s.x.oncoming_lanes().front().ego_in_s;
  const double passed = snap.t + 1.5 + 0.7 + s.options.t_pet_min_s;
  for (const auto& q : r.trajectory.points) {
    if (q.t < passed) EXPECT_LT(q.s, zone_edge) << "t = " << q.t << ": " << r.message;
  }
  if (r.decision == PlanDecision::kYield) {
    EXPECT_NEAR(r.trajectory.points.back().speed, 0.0, 1e-6);
  }
}

TEST(IcmpPlanner, CreptPastTheHoldPointWithTheEarlierClearingItStops) {
  HoldScene s;
  s.options.speed_to_d = SpeedToD::kRamp;  // no comfortable start that waits
  IcmpPlanner planner(s.x, s.vehicle, s.controller, s.options, ConflictModels{});
  const PlanResult r = planner.Plan(AtHold(s, 0.3, 0.02, 1.5));
  EXPECT_EQ(r.decision, PlanDecision::kYield) << r.message;
  ASSERT_FALSE(r.trajectory.empty());
  const double zone_edge = s.x.oncoming_lanes().front().ego_in_s;
  for (const auto& q : r.trajectory.points) EXPECT_LT(q.s, zone_edge) << "t = " << q.t;
  EXPECT_NEAR(r.trajectory.points.back().speed, 0.0, 1e-6);
}

TEST(IcmpPlanner, CreepingAndStillAcceleratingAtTheZoneEdgeItStandsRatherThanCrosses) {
  const HoldScene s;
  IcmpPlanner planner(s.x, s.vehicle, s.controller, s.options, ConflictModels{});
  // a millimetre short of the zone's edge, still accelerating out of the creep: no quintic stop
  // fits in the distance left, but the car can stand
  PlanningSnapshot snap = AtHold(s, s.options.hold_margin_m - 0.049, 0.01, 1.5);
  snap.ego.accel = 0.4;
  const PlanResult r = planner.Plan(snap);
  EXPECT_EQ(r.decision, PlanDecision::kYield) << r.message;
  ASSERT_FALSE(r.trajectory.empty());
  for (const auto& q : r.trajectory.points) {
    EXPECT_LT(q.s, s.x.oncoming_lanes().front().ego_in_s) << "t = " << q.t;
  }
}

TEST(IcmpPlanner, AnEgoSettingOffContinuesItsStartInsteadOfStartingAgainFromRest) {
  const HoldScene s;
  IcmpPlanner planner(s.x, s.vehicle, s.controller, s.options, ConflictModels{});
  // at the hold point on an empty road, 0.1 s into a start: 1 cm/s, accelerating at 0.2 m/s^2.
  // Planned again from rest, the plan would ask for 0 m/s now and the controller would brake the
  // car back to rest, every cycle
  PlanningSnapshot snap =
      testing::EgoOnNominalPath(s, 10.0, s.x.hold_s(s.options.hold_margin_m), 0.01);
  snap.ego.accel = 0.2;
  const PlanResult r = planner.Plan(snap);
  ASSERT_EQ(r.decision, PlanDecision::kGo) << r.message;
  ASSERT_GE(r.trajectory.points.size(), 2u);
  EXPECT_NEAR(r.trajectory.points.front().speed, 0.01, 1e-3);
  EXPECT_NEAR(r.trajectory.points.front().accel, 0.2, 0.05);
  EXPECT_GT(r.trajectory.points[1].speed, 0.02);
}

// The ego inside lane 0's conflict zone at `speed`, one vehicle in lane 1 `arrival` seconds from
// its zone at 12 m/s.
PlanningSnapshot InLaneZero(const HoldScene& s, double speed, double arrival) {
  const world::OncomingLane& lane0 = s.x.oncoming_lanes()[0];
  PlanningSnapshot snap = testing::EgoOnNominalPath(s, 10.0, lane0.ego_in_s + 1.0, speed);
  snap.vehicles.push_back(testing::Arriving(s, snap.t, 7, 1, arrival));
  return snap;
}

// Yielding on the approach (step 10): the ego 25 m short of the hold point at 8 m/s, a platoon in
// lane 0 every 1.5 s. It slows to approach_speed_mps and rolls at it to the point from which the
// comfortable stop ends at the hold point, so a gap finds it moving, and it stops there without
// the least-jerk stop's creep over the last metres (approach_speed_mps 0), which arrives later.
TEST(IcmpPlanner, YieldingOnTheApproachItRollsToTheHoldPointsStopRatherThanCreep) {
  double arrival[2] = {0.0, 0.0};
  for (const double v_roll : {3.5, 0.0}) {
    HoldScene s;
    s.options.approach_speed_mps = v_roll;
    IcmpPlanner planner(s.x, s.vehicle, s.controller, s.options, ConflictModels{});
    const double hold = s.x.hold_s(s.options.hold_margin_m);
    PlanningSnapshot snap = testing::EgoOnNominalPath(s, 10.0, hold - 25.0, 8.0);
    for (int k = 0; k < 8; ++k) {
      snap.vehicles.push_back(testing::Arriving(s, snap.t, k + 1, 0, 0.5 + 1.5 * k));
    }
    const PlanResult r = planner.Plan(snap);
    ASSERT_EQ(r.decision, PlanDecision::kYield) << r.message;
    ASSERT_FALSE(r.trajectory.empty());
    double t_hold = r.trajectory.points.back().t, v_before = 0.0;
    for (const auto& q : r.trajectory.points) {
      if (q.s <= hold - 5.8) v_before = q.speed;  // where the stop from 3.5 m/s begins
      if (q.s >= hold - 0.05) t_hold = std::min(t_hold, q.t);
    }
    EXPECT_NEAR(r.trajectory.points.back().s, hold, 0.05);
    EXPECT_NEAR(r.trajectory.points.back().speed, 0.0, 1e-6);
    if (v_roll > 0.0) EXPECT_NEAR(v_before, v_roll, 0.1);
    arrival[v_roll > 0.0 ? 0 : 1] = t_hold - snap.t;
  }
  EXPECT_LT(arrival[0], arrival[1] - 0.25) << arrival[0] << " s against " << arrival[1] << " s";
}

TEST(IcmpPlanner, InsideAZoneItHoldsBeforeTheNextLaneRatherThanCrossInFrontOfAVehicle) {
  const HoldScene s;
  IcmpPlanner planner(s.x, s.vehicle, s.controller, s.options, ConflictModels{});
  const PlanResult r = planner.Plan(InLaneZero(s, 2.0, 1.0));
  EXPECT_EQ(r.decision, PlanDecision::kYield) << r.message;
  EXPECT_NE(r.message.find("hold before the next lane"), std::string::npos) << r.message;
  ASSERT_FALSE(r.trajectory.empty());
  // the footprint stays out of lane 1's zone and the car ends standing
  const double zone1 = s.x.oncoming_lanes()[1].ego_in_s;
  for (const auto& q : r.trajectory.points) EXPECT_LT(q.s, zone1) << "t = " << q.t;
  EXPECT_NEAR(r.trajectory.points.back().speed, 0.0, 1e-6);
}

// Soak finding (middle_lane_heavy-2304, docs/reliability.md): a footprint 0.1 m short of lane 1's
// zone counted as inside lane 1, so the hold was planned before lane 2 and the car drove on into
// lane 1 ahead of the vehicle there. It stops at once, as short as it can.
TEST(IcmpPlanner, AtTheNextLanesEdgeItStopsThereRatherThanDriveIntoIt) {
  const HoldScene s;
  IcmpPlanner planner(s.x, s.vehicle, s.controller, s.options, ConflictModels{});
  const double zone1 = s.x.oncoming_lanes()[1].ego_in_s;
  PlanningSnapshot snap = testing::EgoOnNominalPath(s, 10.0, zone1 - 0.1, 0.6);
  snap.ego.accel = 0.8;
  snap.vehicles.push_back(testing::Arriving(s, snap.t, 8, 1, 1.2));
  const PlanResult r = planner.Plan(snap);
  EXPECT_EQ(r.decision, PlanDecision::kYield) << r.message;
  ASSERT_FALSE(r.trajectory.empty());
  // from 0.6 m/s the shortest smooth stop takes about 0.1 m: it may touch the zone's edge
  for (const auto& q : r.trajectory.points) EXPECT_LT(q.s, zone1 + 0.15) << "t = " << q.t;
  EXPECT_NEAR(r.trajectory.points.back().speed, 0.0, 1e-6);
}

// Soak finding (far_lane_heavy-1871): standing with its nose a few centimetres into lane 1's zone,
// the ego counted lane 1 as entered and went on into it ahead of the vehicle there. A vehicle in
// the lane still passes a nose that deep; the ego stays where it is.
TEST(IcmpPlanner, WithItsNoseAHairIntoTheNextLaneItStaysWhileAVehicleComes) {
  const HoldScene s;
  IcmpPlanner planner(s.x, s.vehicle, s.controller, s.options, ConflictModels{});
  const double zone1 = s.x.oncoming_lanes()[1].ego_in_s;
  PlanningSnapshot snap = testing::EgoOnNominalPath(s, 10.0, zone1 + 0.1, 0.0);
  snap.vehicles.push_back(testing::Arriving(s, snap.t, 8, 1, 1.5));
  const PlanResult r = planner.Plan(snap);
  EXPECT_EQ(r.decision, PlanDecision::kYield) << r.message;
  ASSERT_FALSE(r.trajectory.empty());
  for (const auto& q : r.trajectory.points) EXPECT_LT(q.s, zone1 + 0.15) << "t = " << q.t;
}

}  // namespace
}  // namespace turnlab::planner
