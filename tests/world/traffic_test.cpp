#include "world/traffic.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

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

// A listed vehicle in lane 0, 40 m before its stop line at its desired 12 m/s, reacting in 0.5 s.
ExplicitVehicle ListedAt40m() {
  ExplicitVehicle e;
  e.distance_to_stop_line_m = 40.0;
  e.speed_mps = 12.0;
  e.desired_speed_mps = 12.0;
  e.reaction_time_s = 0.5;
  return e;
}

// Traffic of `e` alone, no flow, drivers perceiving without error.
TrafficParams Only(const ExplicitVehicle& e) {
  TrafficParams p;
  p.flow_rate_vph = 0.0;
  p.driver.perception_error_sigma = 0.0;
  p.vehicles = {e};
  return p;
}

TEST(DriverModel, YieldingVehicleSlowsJustEnoughAndLetsTheEgoPass) {
  // A crossing ego seen at constant speed: the vehicle yields with a gentle deceleration and
  // reaches the zone only after the ego has cleared it.
  const Intersection x = MakeIntersection();
  const OncomingLane& lane = x.oncoming_lanes()[0];
  ExplicitVehicle e = ListedAt40m();
  e.threshold_h_mps2 = -0.15;
  e.noncompliant = 0;
  Traffic traffic(x, Only(e), RandomStream(2), 30.0);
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

// Soak finding (near_lane_heavy-705, docs/reliability.md): the ego waiting with its nose in lane
// 0, a driver braking for it stopped 2 m behind its nearest corner, inside the conflict zone the
// ego had to sweep through to leave the lane, and the ego drove into it. Short of the zone, a
// driver stops before it.
TEST(DriverModel, ADriverBrakingForTheEgoInItsLaneStopsBeforeTheConflictZone) {
  const Intersection x = MakeIntersection();
  const OncomingLane& lane = x.oncoming_lanes()[0];
  ExplicitVehicle e = ListedAt40m();
  e.noncompliant = 1;  // it never yields: the ego in its lane is all that stops it
  Traffic traffic(x, Only(e), RandomStream(3), 30.0);
  // the ego stands 1.2 m past its entry into lane 0's zone: its nose in the vehicle's path
  const double s_ego = lane.ego_in_s + 1.2;
  const PathPoint at = x.nominal_path().At(s_ego);
  EgoNow now;
  now.footprint = Intersection::Footprint({at.position, at.heading}, {4.8, 1.85}, 1.0);
  EgoHistory history;
  const double dt = 0.01;
  double max_s = -1e9;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * dt;
    history.Push({t, at.position, at.heading, 0.0, 0.0, s_ego});
    traffic.Step(t, dt, history, now);
    max_s = std::max(max_s, traffic.vehicles().front().s);
  }
  const auto& v = traffic.vehicles().front();
  EXPECT_TRUE(v.memory.braking_for_ego);
  EXPECT_LT(v.speed, 0.05);
  EXPECT_LE(max_s, lane.zone_in_s) << "front bumper station; zone entry " << lane.zone_in_s;
}

TEST(TimeToTravel, KnownValues) {
  EXPECT_DOUBLE_EQ(TimeToTravel(10.0, 5.0, 0.0, 15.0), 2.0);
  EXPECT_TRUE(std::isinf(TimeToTravel(10.0, 0.0, 0.0, 15.0)));
  EXPECT_TRUE(std::isinf(TimeToTravel(10.0, 4.0, -1.0, 15.0)));    // stops after 8 m
  EXPECT_NEAR(TimeToTravel(8.0, 0.0, 1.0, 15.0), 4.0, 1e-12);      // s = t^2 / 2
  EXPECT_NEAR(TimeToTravel(100.0, 10.0, 5.0, 10.0), 10.0, 1e-12);  // capped at v_max
}

// ---------------------------------------------------------------------------------------------
// signals (docs/design.md, "Signals")

constexpr double kStep = 0.01;  // [s]

SignalPlan Plan90(double offset_s) {  // 38 s green, 5 s yellow, 2 s all red per phase
  SignalPlan p;
  p.enabled = true;
  p.offset_s = offset_s;
  return p;
}

// Runs the traffic alone (no ego) from t = 0 to t1 and calls visit(t, before, after) on every
// step with the vehicles before and after it.
template <class Visit>
void RunAlone(Traffic& traffic, double t1, Visit visit) {
  const EgoHistory none;
  for (int k = 0; k * kStep < t1; ++k) {
    const std::vector<OncomingVehicle> before = traffic.vehicles();
    traffic.Step(k * kStep, kStep, none, EgoNow{});
    visit((k + 1) * kStep, before, traffic.vehicles());
  }
}

TEST(Signals, NoVehicleCrossesItsStopLineOnRedAndOnlyGoDriversInTheYellowOrAllRed) {
  const Intersection x = MakeIntersection();
  const double line = x.oncoming_lanes()[0].stop_line_s;
  int crossings = 0, on_yellow = 0;
  for (const double flow : {600.0, 1000.0, 1400.0}) {
    for (int seed = 1; seed <= 4; ++seed) {
      TrafficParams p;
      p.flow_rate_vph = flow;
      const SignalPlan plan = Plan90(17.0 * seed);
      Traffic traffic(x, p, RandomStream(seed), 200.0, plan);
      RunAlone(traffic, 200.0, [&](double t, const auto& before, const auto& after) {
        for (std::size_t i = 0; i < after.size(); ++i) {
          if (!(before[i].s < line && after[i].s >= line)) continue;
          ++crossings;
          const SignalState s = plan.StateAt(t);
          // red after the all-red: phase B's time, nobody crosses
          ASSERT_FALSE(s.phase == SignalPhase::kRed && !s.all_red)
              << "flow " << flow << " seed " << seed << " vehicle " << after[i].id << " t " << t;
          if (s.phase != SignalPhase::kGreen) {
            ++on_yellow;
            EXPECT_EQ(after[i].signal_intent, SignalIntent::kGo) << after[i].id << " t " << t;
          }
        }
      });
    }
  }
  EXPECT_GT(crossings, 500);
  EXPECT_GT(on_yellow, 5);  // the sweep does meet yellow-runners
}

TEST(Signals, YellowDecisionStopsWhenComfortableAndGoesOtherwise) {
  // at the yellow onset (offset 52: t = 0 is 38 s into the cycle) two drivers at 13.9 m/s: the
  // comfortable stop needs v^2 / (2 b) = 13.9^2 / 3 = 64.4 m; 80 m ahead it stops, 40 m ahead
  // it goes on through the yellow
  const Intersection x = MakeIntersection();
  TrafficParams p;
  p.flow_rate_vph = 0.0;
  ExplicitVehicle far, near;
  far.lane = 0;
  far.distance_to_stop_line_m = 80.0;
  near.lane = 1;
  near.distance_to_stop_line_m = 40.0;
  p.vehicles = {far, near};
  Traffic traffic(x, p, RandomStream(1), 60.0, Plan90(52.0));
  const double line = x.oncoming_lanes()[0].stop_line_s;
  double near_crossed = -1.0, far_min_gap = 1e9;
  RunAlone(traffic, 30.0, [&](double t, const auto& before, const auto& after) {
    for (std::size_t i = 0; i < after.size(); ++i) {
      const bool is_far = after[i].lane == 0;
      if (is_far) far_min_gap = std::min(far_min_gap, line - after[i].s);
      if (!is_far && before[i].s < line && after[i].s >= line) near_crossed = t;
      if (t < 1.0) {
        EXPECT_EQ(after[i].signal_intent, is_far ? SignalIntent::kStop : SignalIntent::kGo);
      }
    }
  });
  EXPECT_GT(near_crossed, 0.0);
  EXPECT_LT(near_crossed, 5.0);  // within the yellow
  EXPECT_GT(far_min_gap, 0.0);   // stopped before its line, and stood there through the red
  EXPECT_LT(far_min_gap, 3.0);   // at the line (the IDM's standstill gap s0 = 2 m)
  for (const auto& v : traffic.vehicles()) {
    if (v.lane == 0) EXPECT_EQ(v.speed, 0.0);
  }
}

// A queue formed in one lane on red discharges at green: the first driver starts
// startup_delay_s after the green; each following driver startup_delay_s after the gap to the
// driver ahead has opened enough for an IDM acceleration above startup_accel_mps2 (about
// 0.75 s after that driver started: 1.75 s between starts in all); the stop-line headways from
// the fifth vehicle on are the saturation headway documented in docs/design.md ("Signals").
TEST(Signals, QueueDischargesAtGreenWithStartUpDelaysAndSaturationHeadway) {
  const Intersection x = MakeIntersection();
  TrafficParams p;
  p.flow_rate_vph = 1500.0;
  p.lane_shares = {1.0, 0.0, 0.0};
  p.desired_speed_sd_mps = 0.0;
  const SignalPlan plan = Plan90(45.0);  // t = 0 is 45 s into the cycle: green at t = 45 s
  Traffic traffic(x, p, RandomStream(5), 120.0, plan);
  const double line = x.oncoming_lanes()[0].stop_line_s;
  std::vector<int> queue;  // ids standing at the green, front to back
  std::map<int, double> started, crossed;
  RunAlone(traffic, 83.0, [&](double t, const auto& before, const auto& after) {
    if (std::abs(t - 45.0) < kStep / 2) {
      std::vector<std::pair<double, int>> standing;
      for (const auto& v : after) {
        if (v.active && v.speed == 0.0 && v.s < line) standing.push_back({-v.s, v.id});
      }
      std::sort(standing.begin(), standing.end());
      for (const auto& [minus_s, id] : standing) queue.push_back(id);
    }
    for (std::size_t i = 0; i < after.size(); ++i) {
      if (t > 45.0 && before[i].speed == 0.0 && after[i].speed > 0.0 &&
          !started.count(after[i].id)) {
        started[after[i].id] = t - kStep;  // the step at which it got its acceleration
      }
      if (before[i].s < line && after[i].s >= line) crossed[after[i].id] = t;
    }
  });
  ASSERT_GE(queue.size(), 12u);
  queue.resize(12);  // the ones that cross before the yellow
  const double delay = p.signal.startup_delay_s;
  EXPECT_NEAR(started.at(queue[0]) - 45.0, delay, 0.02);
  double start_sum = 0.0;
  for (std::size_t k = 1; k < queue.size(); ++k) {
    const double interval = started.at(queue[k]) - started.at(queue[k - 1]);
    EXPECT_GT(interval, delay + 0.3) << k;
    EXPECT_LT(interval, delay + 0.9) << k;
    start_sum += interval;
  }
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 4; k < queue.size(); ++k, ++n) {
    sum += crossed.at(queue[k]) - crossed.at(queue[k - 1]);
  }
  const double saturation = sum / n;
  EXPECT_GT(saturation, 2.4);  // 2.7 s: IDM T = 1.5 s and a = 1 m/s^2 discharge slowly
  EXPECT_LT(saturation, 3.0);
  std::printf("queue %zu, start interval %.3f s, saturation headway %.3f s over %d\n", queue.size(),
              start_sum / static_cast<double>(queue.size() - 1), saturation, n);
}

}  // namespace
}  // namespace turnlab::world
