// The paper's §5.2 case on assets/scenarios/dense_platoon.yaml: the ICMP planner crosses ahead of
// an oncoming vehicle that then yields, in a gap that the gap-acceptance planner refuses.
#include <gtest/gtest.h>

#include <algorithm>

#include "sim/scenario_loader.h"
#include "sim/simulation.h"

namespace turnlab::sim {
namespace {

Scenario DensePlatoon(const std::string& planner) {
  Scenario s =
      LoadScenarioFile(std::string(TURNLAB_SOURCE_DIR) + "/assets/scenarios/dense_platoon.yaml");
  s.planner.name = planner;
  return s;
}

const DriverOutcome* Driver(const RunLog& log, int id) {
  for (const auto& d : log.drivers) {
    if (d.id == id) return &d;
  }
  return nullptr;
}

// First time [s] the front bumper of vehicle `id` reaches station `s` of its lane (-1: never).
double TimeAtStation(const RunLog& log, int id, double s) {
  for (const auto& v : log.vehicles) {
    if (v.id == id && v.s >= s) return v.t;
  }
  return -1.0;
}

TEST(DensePlatoon, IcmpCrossesAheadOfAVehicleThatYieldsWhereGapAcceptanceWaits) {
  const RunLog icmp = RunScenario(DensePlatoon("icmp"));
  ASSERT_EQ(icmp.status, RunStatus::kCompleted) << icmp.message;
  EXPECT_TRUE(icmp.collisions.empty());

  // the vehicle ICMP counted on when it committed: the cooperating vehicle of the plan in force
  // when the ego entered its first conflict zone (as Table 1 counts predictions)
  const world::Intersection x = MakeIntersection(icmp.scenario);
  double ego_enters = -1.0;
  for (const auto& e : icmp.ego) {
    if (e.path_s >= x.oncoming_lanes().front().ego_in_s) {
      ego_enters = e.state.t;
      break;
    }
  }
  ASSERT_GT(ego_enters, 0.0);
  int cooperating = 0;
  for (const auto& p : icmp.plans) {
    if (p.t <= ego_enters && p.result.decision == planner::PlanDecision::kGo) {
      cooperating = p.result.cooperating_vehicle;
    }
  }
  ASSERT_NE(cooperating, 0) << "ICMP never planned with a cooperating vehicle";
  const DriverOutcome* j = Driver(icmp, cooperating);
  ASSERT_NE(j, nullptr);
  EXPECT_EQ(j->actual, world::Decision::kYield) << "vehicle " << cooperating;

  // it did slow down, and reached its conflict zone only after the ego had crossed the lane
  const world::OncomingLane& lane = x.oncoming_lanes()[j->lane];
  double min_accel = 0.0;
  for (const auto& v : icmp.vehicles) {
    if (v.id == cooperating) min_accel = std::min(min_accel, v.state.accel);
  }
  EXPECT_LT(min_accel, -0.3);
  double ego_cleared = -1.0;
  for (const auto& e : icmp.ego) {
    if (e.path_s >= lane.ego_out_s) {
      ego_cleared = e.state.t;
      break;
    }
  }
  ASSERT_GT(ego_cleared, 0.0);
  const double j_enters = TimeAtStation(icmp, cooperating, lane.zone_in_s);
  EXPECT_TRUE(j_enters < 0.0 || j_enters > ego_cleared)
      << "vehicle enters at " << j_enters << " s, ego cleared at " << ego_cleared << " s";

  // the gap-acceptance planner refuses the same gap: the vehicle goes first, the ego later
  const RunLog gap = RunScenario(DensePlatoon("gap"));
  ASSERT_EQ(gap.status, RunStatus::kCompleted) << gap.message;
  EXPECT_TRUE(gap.collisions.empty());
  const DriverOutcome* j_gap = Driver(gap, cooperating);
  ASSERT_NE(j_gap, nullptr);
  EXPECT_EQ(j_gap->actual, world::Decision::kPreempt);
  const double j_passes = TimeAtStation(gap, cooperating, lane.zone_out_s);
  double gap_ego_enters = -1.0;
  for (const auto& e : gap.ego) {
    if (e.path_s >= lane.ego_in_s) {
      gap_ego_enters = e.state.t;
      break;
    }
  }
  ASSERT_GT(j_passes, 0.0);
  EXPECT_GT(gap_ego_enters, j_passes);
  EXPECT_GT(gap.travel_time, icmp.travel_time + 3.0);
}

}  // namespace
}  // namespace turnlab::sim
