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

// A cycle predicts its traffic once and each candidate's lane again from it: the same numbers as
// predicting everything with that candidate yielding, for the front, the middle and the back of
// a platoon, a lone vehicle, and an id not in the snapshot.
TEST(Prediction, WithYieldingGivesPredictTrafficsNumbersBitForBit) {
  PlanningSnapshot s = TwoLanes();
  OncomingObservation back;  // a third of lane 0's platoon, listed before the others
  back.id = 7;
  back.lane = 0;
  back.s = 8.0;
  back.state.speed = 14.0;
  s.vehicles.insert(s.vehicles.begin(), back);
  const world::IdmParams idm;
  const TrafficPrediction base = PredictTraffic(s, idm, 0, -0.15, 1e9, 12.0);
  for (const int id : {1, 2, 7, 3, 42}) {
    SCOPED_TRACE(id);
    const TrafficPrediction whole = PredictTraffic(s, idm, id, -0.15, 1e9, 12.0);
    const TrafficPrediction lane = WithYielding(base, s, idm, id, -0.15, 1e9);
    ASSERT_EQ(lane.vehicles.size(), whole.vehicles.size());
    EXPECT_EQ(lane.t0, whole.t0);
    for (std::size_t i = 0; i < whole.vehicles.size(); ++i) {
      EXPECT_EQ(lane.vehicles[i].id, whole.vehicles[i].id);
      EXPECT_EQ(lane.vehicles[i].s, whole.vehicles[i].s);  // exact: vectors of doubles
      EXPECT_EQ(lane.vehicles[i].v, whole.vehicles[i].v);
    }
  }
  // the yield is there: vehicle 2 (index 2) braking at 2 m/s^2 falls behind the base
  const TrafficPrediction y2 = WithYielding(base, s, idm, 2, -2.0, 1e9);
  EXPECT_LT(y2.vehicles[2].s.back(), base.vehicles[2].s.back());
}

}  // namespace
}  // namespace turnlab::planner
