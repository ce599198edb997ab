// Run log -> render scenes (replay/run_scene.h): known answers for the conversion of a small
// sim::RunLog built by hand.
#include "replay/run_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace turnlab::replay {
namespace {

constexpr double kPi = std::numbers::pi;

// A run of 0.3 s: the ego heading north (quaternion of +90 deg about z), vehicle 3 going south
// at 10 m/s in both recording instants, vehicle 4 only in the first, vehicle 3 yielding and
// cooperating, vehicle 4 preempting.
sim::RunLog SmallRun() {
  sim::RunLog log;
  log.scenario.planner.name = "icmp";
  for (int k = 0; k <= 30; ++k) {
    sim::EgoSample e;
    e.state.t = 0.01 * k;
    e.state.position = {2.75, -20.0 + 0.08 * k};
    e.state.yaw = kPi / 2;
    e.state.speed = 8.0;
    e.chassis = {2.75, -18.6 + 0.08 * k, 0.7, std::cos(kPi / 4), 0.0, 0.0, std::sin(kPi / 4)};
    log.ego.push_back(e);
  }
  const auto Vehicle = [](double t, int id, double x, double y, world::Decision decision,
                          double a_c) {
    sim::VehicleSample v;
    v.t = t;
    v.id = id;
    v.state.t = t;
    v.state.position = {x, y};
    v.state.yaw = -kPi / 2;
    v.state.speed = 10.0;
    v.box = {4.6, 1.8};
    v.memory.decision = decision;
    v.memory.a_c = a_c;
    return v;
  };
  const double kUndefined = std::numeric_limits<double>::infinity();  // drivers.csv's -999
  log.vehicles = {Vehicle(0.0, 3, -2.75, 20.0, world::Decision::kYield, -0.40),
                  Vehicle(0.0, 4, -6.25, 30.0, world::Decision::kPreempt, kUndefined),
                  Vehicle(0.1, 3, -2.75, 19.0, world::Decision::kYield, -0.10)};
  log.record_times = {0.0, 0.1};
  sim::PlanRecord p;
  p.t = 0.0;
  p.result.decision = planner::PlanDecision::kGo;
  p.result.cooperating_vehicle = 3;
  p.result.message = "cooperating with #3";
  planner::CandidateRecord c;
  c.vehicle_id = 3;
  c.conflict_points = {{-2.0, 1.0}, {-2.5, 1.5}};
  p.result.candidates = {c};
  for (int k = 0; k < 3; ++k) {
    TrajectoryPoint q;
    q.t = 0.2 * k;
    q.position = {2.75, -20.0 + 1.6 * k};
    q.speed = 8.0;
    p.result.trajectory.points.push_back(q);
  }
  log.plans = {p};
  log.end_time = 0.3;
  return log;
}

const render::Vehicle* Find(const render::FrameScene& f, const std::string& label) {
  for (const auto& v : f.vehicles) {
    if (v.label == label) return &v;
  }
  return nullptr;
}

TEST(RunScene, OncomingVehicleIsInterpolatedBetweenTenHertzInstants) {
  const render::FrameScene f = ToFrameScene(SmallRun(), 0.05);
  const render::Vehicle* v = Find(f, "#3");
  ASSERT_NE(v, nullptr);
  EXPECT_NEAR(v->pose.position.x, -2.75, 1e-12);
  EXPECT_NEAR(v->pose.position.y, 19.5, 1e-9);  // halfway between 20 and 19
  EXPECT_NEAR(v->pose.yaw, -kPi / 2, 1e-12);
}

TEST(RunScene, VehicleMissingFromTheNextInstantCarriesOnAtItsVelocity) {
  const render::FrameScene f = ToFrameScene(SmallRun(), 0.05);  // Find points into it
  const render::Vehicle* v = Find(f, "#4");
  ASSERT_NE(v, nullptr);
  EXPECT_NEAR(v->pose.position.y, 30.0 - 10.0 * 0.05, 1e-9);
}

TEST(RunScene, RolesComeFromDriversAndTheCooperatingVehicleOfThePlan) {
  const render::FrameScene f = ToFrameScene(SmallRun(), 0.05);
  ASSERT_NE(Find(f, "#3"), nullptr);
  ASSERT_NE(Find(f, "#4"), nullptr);
  EXPECT_EQ(Find(f, "#3")->role, render::VehicleRole::kCooperating);  // plan overrides yield
  EXPECT_EQ(Find(f, "#4")->role, render::VehicleRole::kPreempting);
  sim::RunLog run = SmallRun();
  run.plans[0].result.cooperating_vehicle = 0;
  const render::FrameScene g = ToFrameScene(run, 0.15);
  ASSERT_NE(Find(g, "#3"), nullptr);
  EXPECT_EQ(Find(g, "#3")->role, render::VehicleRole::kYielding);
  EXPECT_EQ(Find(g, "#4"), nullptr);  // not at the 0.1 s instant: left the road
}

TEST(RunScene, EgoComesFromTheNearestSampleWithChassisYawAndWheels) {
  const render::FrameScene f = ToFrameScene(SmallRun(), 0.104);  // nearest sample t = 0.10
  const render::Vehicle* ego = Find(f, "ego");
  ASSERT_NE(ego, nullptr);
  EXPECT_EQ(ego->role, render::VehicleRole::kEgo);
  EXPECT_NEAR(ego->pose.position.y, -18.6 + 0.8, 1e-9);
  EXPECT_NEAR(ego->pose.yaw, kPi / 2, 1e-12);
  EXPECT_EQ(ego->wheels.size(), 4u);
  EXPECT_DOUBLE_EQ(ego->length, 4.8);
}

TEST(RunScene, HudShowsTheCooperatingVehiclesAcAgainstH) {
  const render::FrameScene f = ToFrameScene(SmallRun(), 0.12);
  ASSERT_TRUE(f.hud.a_c.has_value());
  EXPECT_DOUBLE_EQ(*f.hud.a_c, -0.10);  // the driver of #3 at t = 0.1
  EXPECT_DOUBLE_EQ(*f.hud.threshold_h, -0.15);
  EXPECT_DOUBLE_EQ(*f.hud.ego_speed, 8.0);
  EXPECT_EQ(f.hud.decision, "go, #3 predicted to yield");
}

TEST(RunScene, PathStartsAtTheEgoAndKeepsThePlanAfterT) {
  const render::FrameScene f = ToFrameScene(SmallRun(), 0.1);
  ASSERT_EQ(f.planned_path.size(), 3u);  // ego, then the points at 0.2 and 0.4 s
  EXPECT_NEAR(f.planned_path[0].y, -20.0 + 0.8, 1e-9);
  EXPECT_NEAR(f.planned_path[1].y, -18.4, 1e-12);
  EXPECT_EQ(f.conflict_points.size(), 2u);
}

TEST(RunScene, FramesCoverTheLoggedTimeAtTheFrameRate) {
  EXPECT_EQ(ToFrameScenes(SmallRun(), 10.0).size(), 4u);    // 0, 0.1, 0.2, 0.3
  EXPECT_EQ(ToFrameScenes(SmallRun(), 30.0).size(), 10u);   // 0 .. 0.3 in 1/30 s
  EXPECT_TRUE(ToFrameScenes(sim::RunLog{}, 10.0).empty());  // no ego sample, no frame
}

TEST(RunScene, SignalHeadsAndHudFollowThePhaseOfEachRoad) {
  sim::RunLog log = SmallRun();
  EXPECT_TRUE(ToFrameScene(log, 0.1).signal_heads.empty());  // no signal
  EXPECT_TRUE(ToFrameScene(log, 0.1).hud.signal.empty());
  log.scenario.signal.enabled = true;
  log.scenario.signal.offset_s = 50.0;  // t = 0.1 is 40.1 s into the cycle: A yellow, B red
  const render::FrameScene f = ToFrameScene(log, 0.1);
  ASSERT_EQ(f.signal_heads.size(), 4u);  // east, north, west, south
  EXPECT_EQ(f.signal_heads[0].lamp, render::SignalLamp::kRed);
  EXPECT_EQ(f.signal_heads[1].lamp, render::SignalLamp::kYellow);
  EXPECT_EQ(f.signal_heads[2].lamp, render::SignalLamp::kRed);
  EXPECT_EQ(f.signal_heads[3].lamp, render::SignalLamp::kYellow);
  // the south head stands at the kerb end of the ego's stop line: y = -16.5 + 0.3,
  // x = 1 + 3 * 3.5 + 1
  EXPECT_NEAR(f.signal_heads[3].position.x, 12.5, 1e-9);
  EXPECT_NEAR(f.signal_heads[3].position.y, -16.2, 1e-9);
  EXPECT_EQ(f.hud.signal, "yellow");
  EXPECT_NEAR(*f.hud.signal_left, 2.9, 1e-9);
  log.scenario.signal.offset_s = 46.0;  // 44.1 s: all red, 45.9 s to A's green
  const render::FrameScene r = ToFrameScene(log, 0.1);
  EXPECT_EQ(r.hud.signal, "all red");
  EXPECT_NEAR(*r.hud.signal_left, 45.9, 1e-9);
  EXPECT_EQ(r.signal_heads[0].lamp, render::SignalLamp::kRed);
  log.scenario.signal.offset_s = 0.0;  // green for A, red for B
  EXPECT_EQ(ToFrameScenes(log, 10.0)[0].signal_heads[0].lamp, render::SignalLamp::kRed);
  EXPECT_EQ(ToFrameScenes(log, 10.0)[0].signal_heads[1].lamp, render::SignalLamp::kGreen);
}

TEST(RunScene, StaticSceneOfTheDefaultIntersection) {
  const render::StaticScene s =
      ToStaticScene(world::Intersection(world::IntersectionParams{}, VehicleBox{}, 1.0));
  ASSERT_EQ(s.stop_lines.size(), 4u);
  // east leg: stop line at 11.5 + 4 + 1 = 16.5 m across the westbound approach y = 1 .. 11.5
  EXPECT_NEAR(s.stop_lines[0].a.x, 16.5, 1e-12);
  EXPECT_NEAR(s.stop_lines[0].a.y, 1.0, 1e-12);
  EXPECT_NEAR(s.stop_lines[0].b.y, 11.5, 1e-12);
  // north leg (turned by 90 deg): the southbound approach lies at x < 0
  EXPECT_NEAR(s.stop_lines[1].a.x, -1.0, 1e-12);
  EXPECT_NEAR(s.stop_lines[1].b.x, -11.5, 1e-12);
  EXPECT_NEAR(s.stop_lines[1].a.y, 16.5, 1e-12);
  EXPECT_EQ(s.crosswalks.size(), 4u);
}

}  // namespace
}  // namespace turnlab::replay
