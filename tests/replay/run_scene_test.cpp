// Run folder -> render scenes (replay/run_scene.h): known answers for the conversion of the logs.
#include "replay/run_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace turnlab::replay {
namespace {

constexpr double kPi = std::numbers::pi;

// A run of 0.3 s: the ego heading north (quaternion of +90 deg about z), vehicle 3 going south
// at 10 m/s in both recording rows, vehicle 4 only in the first row, vehicle 3 yielding and
// cooperating, vehicle 4 preempting.
ReplayRun SmallRun() {
  ReplayRun run;
  for (int k = 0; k <= 30; ++k) {
    EgoRow e;
    e.t = 0.01 * k;
    e.x = 2.75;
    e.y = -20.0 + 0.08 * k;
    e.speed = 8.0;
    e.chassis = {2.75, -18.6 + 0.08 * k, 0.7};
    e.chassis_orientation = {0.0, 0.0, std::sin(kPi / 4), std::cos(kPi / 4)};
    run.ego.push_back(e);
  }
  run.tracks = {{0.0, 3, -2.75, 20.0, 0.0, -10.0, -kPi / 2, 4.6, 1.8},
                {0.0, 4, -6.25, 30.0, 0.0, -10.0, -kPi / 2, 4.6, 1.8},
                {0.1, 3, -2.75, 19.0, 0.0, -10.0, -kPi / 2, 4.6, 1.8}};
  run.drivers = {{0.0, 3, "yield", -0.40},
                 {0.0, 4, "preempt", -999.0},
                 {0.1, 3, "yield", -0.10},
                 {0.1, 4, "preempt", -999.0}};
  PlanRow p;
  p.t = 0.0;
  p.decision = "go";
  p.cooperating_vehicle = 3;
  p.message = "cooperating with #3";
  p.conflict_points = {{-2.0, 1.0}, {-2.5, 1.5}};
  p.trajectory = {{0.0, 2.75, -20.0, 8.0}, {0.2, 2.75, -18.4, 8.0}, {0.4, 2.75, -16.8, 8.0}};
  run.plans = {p};
  run.duration_s = 0.3;
  run.scene.planner = "icmp";
  return run;
}

const render::Vehicle* Find(const render::FrameScene& f, const std::string& label) {
  for (const auto& v : f.vehicles) {
    if (v.label == label) return &v;
  }
  return nullptr;
}

TEST(RunScene, OncomingVehicleIsInterpolatedBetweenTenHertzRows) {
  const render::FrameScene f = ToFrameScene(SmallRun(), 0.05);
  const render::Vehicle* v = Find(f, "#3");
  ASSERT_NE(v, nullptr);
  EXPECT_NEAR(v->pose.position.x, -2.75, 1e-12);
  EXPECT_NEAR(v->pose.position.y, 19.5, 1e-9);  // halfway between 20 and 19
  EXPECT_NEAR(v->pose.yaw, -kPi / 2, 1e-12);
}

TEST(RunScene, VehicleMissingFromTheNextRowCarriesOnAtItsVelocity) {
  const render::Vehicle* v = Find(ToFrameScene(SmallRun(), 0.05), "#4");
  ASSERT_NE(v, nullptr);
  EXPECT_NEAR(v->pose.position.y, 30.0 - 10.0 * 0.05, 1e-9);
}

TEST(RunScene, RolesComeFromDriversAndTheCooperatingVehicleOfThePlan) {
  const render::FrameScene f = ToFrameScene(SmallRun(), 0.05);
  ASSERT_NE(Find(f, "#3"), nullptr);
  ASSERT_NE(Find(f, "#4"), nullptr);
  EXPECT_EQ(Find(f, "#3")->role, render::VehicleRole::kCooperating);  // plan overrides yield
  EXPECT_EQ(Find(f, "#4")->role, render::VehicleRole::kPreempting);
  ReplayRun run = SmallRun();
  run.plans[0].cooperating_vehicle = 0;
  const render::FrameScene g = ToFrameScene(run, 0.15);
  ASSERT_NE(Find(g, "#3"), nullptr);
  EXPECT_EQ(Find(g, "#3")->role, render::VehicleRole::kYielding);
  EXPECT_EQ(Find(g, "#4"), nullptr);  // not in the 0.1 s row: left the road
}

TEST(RunScene, EgoComesFromTheNearestRowWithChassisYawAndWheels) {
  const render::FrameScene f = ToFrameScene(SmallRun(), 0.104);  // nearest row t = 0.10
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
  EXPECT_DOUBLE_EQ(*f.hud.a_c, -0.10);  // drivers.csv of #3 at t = 0.1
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
  EXPECT_EQ(ToFrameScenes(SmallRun(), 10.0).size(), 4u);   // 0, 0.1, 0.2, 0.3
  EXPECT_EQ(ToFrameScenes(SmallRun(), 30.0).size(), 10u);  // 0 .. 0.3 in 1/30 s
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
