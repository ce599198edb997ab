#include "planner/prediction.h"

#include <gtest/gtest.h>

#include <cmath>

namespace turnlab::planner {
namespace {

// Two oncoming lanes: a platoon of two in lane 0, one vehicle in lane 1.
PlanningSnapshot TwoLanes() {
  PlanningSnapshot s;
  s.t = 3.0;
  auto add = [&](int id, int lane, double station, double speed) {
    OncomingObservation o;
    o.id = id;
    o.lane = lane;
    o.s = station;
    o.state.speed = speed;
    s.vehicles.push_back(o);
  };
  add(1, 0, 40.0, 12.0);
  add(2, 0, 25.0, 13.0);
  add(3, 1, 30.0, 11.0);
  return s;
}

TEST(Prediction, YieldingVehicleDeceleratesAtHThenStops) {
  const PlanningSnapshot s = TwoLanes();
  const TrafficPrediction p = PredictTraffic(s, world::IdmParams{}, 3, -2.0, 1e9, 10.0, 0.1);
  ASSERT_GE(p.steps(), 101);
  // v_k = 11 - 2 (0.1 k) until it stops at k = 55 (5.5 s), s by the trapezoid rule
  EXPECT_NEAR(p.vehicles[2].v[10], 9.0, 1e-12);
  EXPECT_NEAR(p.vehicles[2].s[10], 30.0 + 0.5 * (11.0 + 9.0) * 1.0, 1e-9);
  EXPECT_EQ(p.vehicles[2].v[100], 0.0);
  EXPECT_NEAR(p.vehicles[2].s[100], 30.0 + 11.0 * 11.0 / 4.0, 1e-9);
}

TEST(Prediction, FollowerOfAYieldingLeaderBrakesOtherLanesDoNot) {
  const PlanningSnapshot s = TwoLanes();
  const world::IdmParams idm;
  const TrafficPrediction free = PredictTraffic(s, idm, 0, -0.15, 1e9, 20.0);
  const TrafficPrediction y1 = PredictTraffic(s, idm, 1, -0.15, 1e9, 20.0);
  EXPECT_LT(y1.vehicles[0].s.back(), free.vehicles[0].s.back());
  EXPECT_LT(y1.vehicles[1].s.back(), free.vehicles[1].s.back());
  EXPECT_EQ(y1.vehicles[2].s, free.vehicles[2].s);
}

}  // namespace
}  // namespace turnlab::planner
