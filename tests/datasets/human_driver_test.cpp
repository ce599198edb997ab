#include "datasets/human_driver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "common/angles.h"
#include "sim/simulation.h"

namespace turnlab::datasets {
namespace {

using namespace turnlab::sim;  // the run loop and its log, under test here

Scenario Flow(double vph, int seed) {
  Scenario s;
  s.name = "human";
  s.seed = seed;
  s.duration_s = 45.0;
  s.traffic.flow_rate_vph = vph;
  return s;
}

RunLog RunHuman(const Scenario& s, const HumanTraits& traits) {
  const HumanDriverParams params;
  return RunScenario(s, [&](const world::Intersection& ix) {
    return std::make_unique<HumanDriver>(ix, params, traits, s.ego.vehicle.box(),
                                         s.ego.vehicle.rear_overhang_m);
  });
}

TEST(HumanDriver, PathStartsOnTheApproachAndEndsOnTheExitLaneWithZeroCurvature) {
  const Scenario s = Flow(0.0, 1);
  const world::Intersection ix = MakeIntersection(s);
  HumanTraits t;
  t.turn_in_offset = 1.0;
  t.turn_out_offset = -0.5;
  t.arm_in = 0.8;
  t.arm_out = 1.2;
  const Path p = HumanPath(ix, t);
  EXPECT_NEAR(p.points().front().position.x, ix.ego_lane_x(), 1e-9);
  EXPECT_NEAR(p.points().back().position.y, ix.exit_lane_y(), 1e-9);
  EXPECT_NEAR(p.points().back().heading, kPi, 1e-9);
  // turn-in at the box edge + 1 m: the curvature is zero there and at the turn-out point
  const double s_in = ix.params().approach_length_m + ix.stop_line_distance() - ix.box_half() + 1.0;
  EXPECT_NEAR(p.CurvatureAt(s_in), 0.0, 1e-6);
  EXPECT_NEAR(p.PositionAt(s_in).y, -ix.box_half() + 1.0, 1e-6);
  // within the car's steering limit (tan 35 deg / 2.8 m = 0.25 1/m)
  EXPECT_LT(p.MaxAbsCurvature(), 0.2);
}

TEST(HumanDriver, LaterTurnInCrossesEveryLaneFurtherNorth) {
  // a later turn-in (tighter corner) shifts the curve north, where the southbound lanes'
  // stations are smaller
  const Scenario s = Flow(0.0, 1);
  const world::Intersection ix = MakeIntersection(s);
  HumanTraits wide, tight;
  wide.turn_in_offset = -2.0;
  tight.turn_in_offset = 2.0;
  const auto& box = s.ego.vehicle;
  const auto cw = SweepCrossings(ix, HumanPath(ix, wide), box.box(), box.rear_overhang_m);
  const auto ct = SweepCrossings(ix, HumanPath(ix, tight), box.box(), box.rear_overhang_m);
  ASSERT_EQ(cw.size(), 3u);
  ASSERT_EQ(ct.size(), 3u);
  for (int l = 0; l < 3; ++l) {
    EXPECT_LT(cw[l].zone_in_s, cw[l].cross_s);
    EXPECT_LT(cw[l].cross_s, cw[l].zone_out_s);
    EXPECT_LT(cw[l].ego_in_s, cw[l].ego_cross_s);
    EXPECT_LT(cw[l].ego_cross_s, cw[l].ego_out_s);
  }
  // with the later turn-in the path crosses every lane further north (smaller lane station)
  for (int l = 0; l < 3; ++l) EXPECT_LT(ct[l].cross_s, cw[l].cross_s) << "lane " << l;
  EXPECT_LT(ct[0].cross_s, cw[0].cross_s - 0.5);
}

TEST(HumanDriver, DrawnTraitsAreDeterministicAndWithinTheirBounds) {
  const HumanDriverParams p;
  RandomStream a(7), b(7);
  for (int i = 0; i < 200; ++i) {
    const HumanTraits ta = DrawHumanTraits(p, a);
    const HumanTraits tb = DrawHumanTraits(p, b);
    EXPECT_EQ(ta.threshold_h, tb.threshold_h);
    EXPECT_EQ(ta.turn_in_offset, tb.turn_in_offset);
    EXPECT_LE(std::abs(ta.threshold_h - p.threshold_h_mps2), 2.5 * p.threshold_h_sd_mps2 + 1e-12);
    EXPECT_GE(ta.arm_in, p.arm_scale_min);
    EXPECT_LT(ta.arm_in, p.arm_scale_max);
    EXPECT_GE(ta.decel, 1.0);
  }
}

TEST(HumanDriver, CompletesTurnsWithoutCollisionInLowFlow) {
  const HumanDriverParams p;
  int completed = 0;
  for (int seed = 1; seed <= 6; ++seed) {
    RandomStream rng = RandomStream(seed).Fork("human");
    const RunLog log = RunHuman(Flow(400.0, seed), DrawHumanTraits(p, rng));
    EXPECT_TRUE(log.collisions.empty()) << "seed " << seed;
    EXPECT_EQ(log.planner, "human");
    if (log.status == RunStatus::kCompleted) ++completed;
  }
  EXPECT_EQ(completed, 6);
}

TEST(HumanDriver, EmptyRoadCommitsWithoutStopping) {
  const RunLog log = RunHuman(Flow(0.0, 1), HumanTraits{});
  ASSERT_EQ(log.status, RunStatus::kCompleted) << log.message;
  double min_speed = 1e9;
  for (const auto& e : log.ego) min_speed = std::min(min_speed, e.state.speed);
  EXPECT_GT(min_speed, 2.0);
  int commits = 0;
  for (const auto& pl : log.plans) commits += pl.result.message == "commit";
  EXPECT_EQ(commits, 1);
}

TEST(HumanDriver, WaitsInTheTurningBoxWhenHighFlowGapsAreShort) {
  // 1800 veh/h over three lanes with 1.2 s minimum headways: a standing wait at the hold point
  // before the first oncoming lane, and no contact
  Scenario s = Flow(1800.0, 5);
  s.duration_s = 20.0;
  const HumanTraits traits;  // the median driver
  const RunLog log = RunHuman(s, traits);
  EXPECT_TRUE(log.collisions.empty());
  const world::Intersection ix = MakeIntersection(s);
  const HumanDriver driver(ix, HumanDriverParams{}, traits, s.ego.vehicle.box(),
                           s.ego.vehicle.rear_overhang_m);
  int waits = 0;
  for (const auto& pl : log.plans) waits += pl.result.message == "wait";
  EXPECT_GT(waits, 20);  // > 2 s of rejected gaps
  // the first time it stands still, it is in the box (front past the box's south edge), short
  // of the first oncoming lane
  bool stood = false;
  for (const auto& e : log.ego) {
    if (e.state.speed < 0.05) {
      stood = true;
      const double s_on = driver.path().Project(e.state.position).s;
      EXPECT_LT(s_on, driver.crossings()[0].ego_in_s);
      EXPECT_GT(s_on, driver.crossings()[0].ego_in_s - 2.0);
      EXPECT_GT(e.state.position.y + s.ego.vehicle.length_m - s.ego.vehicle.rear_overhang_m,
                -ix.box_half());
      break;
    }
  }
  EXPECT_TRUE(stood);
}

}  // namespace
}  // namespace turnlab::datasets
