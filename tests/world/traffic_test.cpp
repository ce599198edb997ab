#include "world/traffic.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace turnlab::world {
namespace {

Intersection MakeIntersection() {
  return Intersection(IntersectionParams{}, VehicleBox{4.8, 1.85}, 1.0);
}

TEST(Flow, HeadwaysMatchRequestedFlowRateWithinFivePercent) {
  const Intersection x = MakeIntersection();
  for (const double flow : {400.0, 900.0, 1500.0}) {
    TrafficParams p;
    p.flow_rate_vph = flow;
    const double duration = 4000.0 * 3600.0 / (flow / 3.0);  // [s] ~4000 arrivals per lane
    const Traffic traffic(x, p, RandomStream(7), duration);
    std::vector<int> per_lane(3, 0);
    for (const auto& v : traffic.vehicles()) {
      if (v.spawn_time > 0.0) ++per_lane[v.lane];
    }
    int total = 0;
    for (const int n : per_lane) {
      EXPECT_NEAR(n, flow / 3.0 * duration / 3600.0, 0.05 * flow / 3.0 * duration / 3600.0);
      total += n;
    }
    EXPECT_NEAR(total, flow * duration / 3600.0, 0.05 * flow * duration / 3600.0) << flow;
  }
}

TEST(Flow, HeadwaysNeverFallBelowTheShift) {
  const Intersection x = MakeIntersection();
  TrafficParams p;
  p.flow_rate_vph = 1800.0;
  const Traffic traffic(x, p, RandomStream(3), 3600.0);
  std::vector<double> last(3, -1e9);
  for (const auto& v : traffic.vehicles()) {
    if (v.spawn_time <= 0.0) continue;
    EXPECT_GE(v.spawn_time - last[v.lane], p.min_headway_s - 1e-9);
    last[v.lane] = v.spawn_time;
  }
}

TEST(Flow, SameSeedSamePopulationOtherSeedOther) {
  const Intersection x = MakeIntersection();
  TrafficParams p;
  const Traffic a(x, p, RandomStream(11), 120.0);
  const Traffic b(x, p, RandomStream(11), 120.0);
  const Traffic c(x, p, RandomStream(12), 120.0);
  ASSERT_EQ(a.vehicles().size(), b.vehicles().size());
  for (std::size_t i = 0; i < a.vehicles().size(); ++i) {
    EXPECT_EQ(a.vehicles()[i].spawn_time, b.vehicles()[i].spawn_time);
    EXPECT_EQ(a.vehicles()[i].traits.threshold_h, b.vehicles()[i].traits.threshold_h);
  }
  EXPECT_NE(a.vehicles().front().spawn_time + a.vehicles().back().spawn_time,
            c.vehicles().front().spawn_time + c.vehicles().back().spawn_time);
}

// One listed vehicle in lane 0 at speed v_s and distance d to the conflict point; the ego seen
// moving at constant speed so that it reaches the conflict point in t_l seconds.
Decision DecisionFor(double v_s, double d, double t_l, double h, double delay_threshold) {
  const Intersection x = MakeIntersection();
  const OncomingLane& lane = x.oncoming_lanes()[0];
  TrafficParams p;
  p.flow_rate_vph = 0.0;
  p.driver.perception_error_sigma = 0.0;
  ExplicitVehicle e;
  e.lane = 0;
  e.distance_to_stop_line_m = lane.stop_line_s - (lane.conflict_s - d);
  e.speed_mps = v_s;
  e.threshold_h_mps2 = h;
  e.delay_threshold_s = delay_threshold;
  e.reaction_time_s = 0.0;
  e.noncompliant = 0;
  p.vehicles = {e};
  Traffic traffic(x, p, RandomStream(1), 10.0);
  EgoHistory history;
  const double ego_speed = 5.0;
  history.Push({0.0, {}, 0.0, ego_speed, 0.0, lane.ego_cross_s - ego_speed * t_l});
  traffic.Step(0.0, 0.01, history, EgoNow{});
  return traffic.vehicles().front().memory.decision;
}

TEST(DriverModel, YieldsExactlyWhenPhysicalCooperativeAccelExceedsThreshold) {
  // v_s = 12 m/s, d = 60 m: a_c(T_l) = 2 (60 - 12 T_l) / T_l^2 equals H = -0.15 at T_l = 5.1536 s
  // (root of 0.15 T^2 - 24 T + 120 = 0); the delay branch is switched off (delta_i = 0)
  const double h = -0.15;
  const double t_star = (24.0 - std::sqrt(24.0 * 24.0 - 4 * 0.15 * 120.0)) / (2 * 0.15);
  EXPECT_NEAR(PhysicalCooperativeAccel(60.0, 12.0, t_star), h, 1e-9);
  EXPECT_EQ(DecisionFor(12.0, 60.0, t_star - 0.02, h, 0.0), Decision::kYield);
  EXPECT_EQ(DecisionFor(12.0, 60.0, t_star + 0.02, h, 0.0), Decision::kPreempt);
  EXPECT_EQ(DecisionFor(12.0, 60.0, 3.0, h, 0.0), Decision::kYield);
}

TEST(DriverModel, DelayBranchYieldsBelowDelayThreshold) {
  // H = +5 switches the a_c branch off (a_c > 5 would mean racing ahead). The yield delay is
  // t_clear_ego + t_safe - d_entry / v_s.
  const Intersection x = MakeIntersection();
  const OncomingLane& lane = x.oncoming_lanes()[0];
  const double v_s = 12.0, d = 60.0, t_l = 7.0, ego_speed = 5.0;
  const double d_entry = d - (lane.conflict_s - lane.zone_in_s);
  const double t_clear_ego = t_l + (lane.ego_out_s - lane.ego_cross_s) / ego_speed;
  const double delay = t_clear_ego + 1.0 - d_entry / v_s;
  ASSERT_GT(delay, 0.5);
  EXPECT_EQ(DecisionFor(v_s, d, t_l, 5.0, delay + 0.05), Decision::kYield);
  EXPECT_EQ(DecisionFor(v_s, d, t_l, 5.0, delay - 0.05), Decision::kPreempt);
}

TEST(DriverModel, NoInteractionWhenEgoArrivesLongAfterTheVehicleClears) {
  EXPECT_EQ(DecisionFor(12.0, 30.0, 20.0, -0.15, 3.39), Decision::kNone);
}

TEST(DriverModel, WaitingEgoDoesNotStopTheOncomingFlow) {
  // The ego stands at its hold point (T_l = inf). With raw eq. 3 (a_c -> 0- > H) every driver
  // would "yield"; with the physical branch they drive on at speed.
  const Intersection x = MakeIntersection();
  TrafficParams p;
  p.flow_rate_vph = 1200.0;
  const double duration = 90.0, dt = 0.01;
  Traffic traffic(x, p, RandomStream(5), duration);
  EgoHistory history;
  const double hold = x.hold_s();
  const PathPoint at = x.nominal_path().At(hold);
  EgoNow now;
  now.footprint = Intersection::Footprint({at.position, at.heading}, {4.8, 1.85}, 1.0);
  double min_speed_in_zone = 1e9;
  int yielding_steps = 0;
  for (int k = 0; k < static_cast<int>(duration / dt); ++k) {
    const double t = k * dt;
    history.Push({t, at.position, at.heading, 0.0, 0.0, hold});
    traffic.Step(t, dt, history, now);
    for (const auto& v : traffic.vehicles()) {
      if (!v.active) continue;
      const OncomingLane& lane = x.oncoming_lanes()[v.lane];
      if (v.s >= lane.zone_in_s && v.s - v.box.length <= lane.zone_out_s && t > 20.0) {
        min_speed_in_zone = std::min(min_speed_in_zone, v.speed);
      }
      if (v.memory.decision == Decision::kYield) ++yielding_steps;
    }
  }
  EXPECT_EQ(yielding_steps, 0);
  EXPECT_GT(min_speed_in_zone, 0.7 * p.idm.desired_speed_mps);
}

TEST(DriverModel, YieldingVehicleSlowsJustEnoughAndLetsTheEgoPass) {
  // A crossing ego seen at constant speed: the vehicle yields with a gentle deceleration and
  // reaches the zone only after the ego has cleared it.
  const Intersection x = MakeIntersection();
  const OncomingLane& lane = x.oncoming_lanes()[0];
  TrafficParams p;
  p.flow_rate_vph = 0.0;
  p.driver.perception_error_sigma = 0.0;
  ExplicitVehicle e;
  e.distance_to_stop_line_m = 40.0;
  e.speed_mps = 12.0;
  e.desired_speed_mps = 12.0;
  e.threshold_h_mps2 = -0.15;
  e.reaction_time_s = 0.5;
  e.noncompliant = 0;
  p.vehicles = {e};
  Traffic traffic(x, p, RandomStream(2), 30.0);
  EgoHistory history;
  const double ego_speed = 5.0, dt = 0.01;
  const double ego_s0 = lane.ego_cross_s - ego_speed * 4.0;  // 4 s to the conflict point
  double min_accel = 0.0, t_ego_clear = -1.0, t_vehicle_entry = -1.0;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * dt;
    const double s = ego_s0 + ego_speed * t;
    const PathPoint at = x.nominal_path().At(s);
    history.Push({t, at.position, at.heading, ego_speed, 0.0, s});
    EgoNow now;
    now.footprint = Intersection::Footprint({at.position, at.heading}, {4.8, 1.85}, 1.0);
    now.velocity = Heading(at.heading) * ego_speed;
    traffic.Step(t, dt, history, now);
    const auto& v = traffic.vehicles().front();
    min_accel = std::min(min_accel, v.accel);
    if (t_ego_clear < 0 && s >= lane.ego_out_s) t_ego_clear = t;
    if (t_vehicle_entry < 0 && v.s >= lane.zone_in_s) t_vehicle_entry = t;
  }
  const auto& v = traffic.vehicles().front();
  EXPECT_EQ(v.memory.actual, Decision::kYield);
  ASSERT_GT(t_ego_clear, 0.0);
  ASSERT_GT(t_vehicle_entry, 0.0);
  EXPECT_GT(t_vehicle_entry, t_ego_clear);
  EXPECT_GT(min_accel, -3.0);  // slowed, never an emergency stop
  EXPECT_LT(min_accel, -0.05);
}

TEST(TimeToTravel, KnownValues) {
  EXPECT_DOUBLE_EQ(TimeToTravel(10.0, 5.0, 0.0, 15.0), 2.0);
  EXPECT_TRUE(std::isinf(TimeToTravel(10.0, 0.0, 0.0, 15.0)));
  EXPECT_TRUE(std::isinf(TimeToTravel(10.0, 4.0, -1.0, 15.0)));    // stops after 8 m
  EXPECT_NEAR(TimeToTravel(8.0, 0.0, 1.0, 15.0), 4.0, 1e-12);      // s = t^2 / 2
  EXPECT_NEAR(TimeToTravel(100.0, 10.0, 5.0, 10.0), 10.0, 1e-12);  // capped at v_max
}

}  // namespace
}  // namespace turnlab::world
