#include "vehicles/bullet_world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/angles.h"

namespace turnlab::vehicles {
namespace {

VehicleState StartAt(double speed, double yaw = 0.0) {
  VehicleState s;
  s.position = {0.0, 0.0};
  s.yaw = yaw;
  s.speed = speed;
  return s;
}

TEST(BulletWorld, EgoStartsSettledAtItsStartState) {
  BulletWorld world;
  VehicleParams p;
  const VehicleState start = StartAt(0.0, DegToRad(40.0));
  RaycastVehicle& ego = world.AddEgo(p, start);
  double max_dz = 0.0, max_drift = 0.0;
  const double z0 = ego.chassis_pose().z;
  for (int i = 0; i < 200; ++i) {
    ego.SetControls({0.0, 0.0});
    world.Step();
    max_dz = std::max(max_dz, std::abs(ego.chassis_pose().z - z0));
    max_drift = std::max(max_drift, Distance(ego.state().position, start.position));
  }
  std::printf("settled start: max body height change %.2e m, drift %.2e m\n", max_dz, max_drift);
  EXPECT_LT(max_dz, 1e-4);
  EXPECT_LT(max_drift, 1e-4);
  EXPECT_NEAR(ego.state().yaw, start.yaw, 1e-4);
  EXPECT_NEAR(world.time(), 2.0, 1e-12);
}

TEST(BulletWorld, EgoKeepsItsStartSpeedWithZeroAccelCommand) {
  BulletWorld world;
  RaycastVehicle& ego = world.AddEgo(VehicleParams{}, StartAt(10.0));
  double min_v = 1e9, max_v = 0.0, max_dz = 0.0;
  const double z0 = ego.chassis_pose().z;
  for (int i = 0; i < 300; ++i) {
    ego.SetControls({0.0, 0.0});
    world.Step();
    min_v = std::min(min_v, ego.state().speed);
    max_v = std::max(max_v, ego.state().speed);
    max_dz = std::max(max_dz, std::abs(ego.chassis_pose().z - z0));
  }
  std::printf(
      "cruise at 10 m/s, accel 0: speed in [%.4f, %.4f], x after 3 s %.3f m, max body "
      "height change %.2e m\n",
      min_v, max_v, ego.state().position.x, max_dz);
  EXPECT_LT(max_dz, 1e-3);  // started settled: no drop or bounce
  EXPECT_NEAR(min_v, 10.0, 0.05);
  EXPECT_NEAR(max_v, 10.0, 0.05);
  EXPECT_NEAR(ego.state().position.x, 30.0, 0.1);
  EXPECT_NEAR(ego.state().position.y, 0.0, 0.01);
}

// Mean yaw rate and speed of the Bullet car held at 5 m/s with a fixed steering angle `delta`,
// over 10..15 s, and the kinematic bicycle's v tan(delta) / L at that speed.
struct YawRates {
  double bullet = 0.0, kinematic = 0.0, speed = 0.0, steer = 0.0;
};
YawRates SteadyYawRate(double delta) {
  BulletWorld world;
  VehicleParams p;
  RaycastVehicle& ego = world.AddEgo(p, StartAt(5.0));
  double sum_rate = 0.0, sum_v = 0.0;
  int n = 0;
  for (int i = 0; i < 1500; ++i) {
    const double v = ego.state().speed;
    ego.SetControls({1.0 * (5.0 - v), delta});
    world.Step();
    if (world.time() > 10.0) {  // steady state over the last 5 s
      sum_rate += ego.state().yaw_rate;
      sum_v += ego.state().speed;
      ++n;
    }
  }
  YawRates r;
  r.bullet = sum_rate / n;
  r.speed = sum_v / n;
  r.kinematic = r.speed * std::tan(delta) / p.wheelbase_m;
  r.steer = ego.state().steer;
  return r;
}

TEST(BulletWorld, SteadyStateYawRateAt5MpsMatchesKinematicBicycleWithin3Percent) {
  for (const double delta : {0.2, -0.1}) {  // radius 13.8 m left, 27.9 m right
    const YawRates r = SteadyYawRate(delta);
    const double err = (r.bullet - r.kinematic) / r.kinematic;
    std::printf(
        "yaw rate at %.3f m/s, delta %+.2f rad: bullet %+.5f rad/s, kinematic %+.5f rad/s, "
        "error %+.2f %%\n",
        r.speed, delta, r.bullet, r.kinematic, 100.0 * err);
    EXPECT_NEAR(r.speed, 5.0, 0.05);
    EXPECT_LT(std::abs(err), 0.03) << delta;
    EXPECT_DOUBLE_EQ(r.steer, delta);
  }
}

TEST(BulletWorld, BrakingFrom10MpsStopsNearVSquaredOver2aAndStandsStill) {
  BulletWorld world;
  RaycastVehicle& ego = world.AddEgo(VehicleParams{}, StartAt(10.0));
  const double a = 4.0;
  double stop_x = -1.0, stop_t = -1.0;
  for (int i = 0; i < 1000 && stop_x < 0.0; ++i) {
    ego.SetControls({-a, 0.0});
    world.Step();
    if (ego.state().speed < 0.05) {
      stop_x = ego.state().position.x;
      stop_t = world.time();
    }
  }
  const double expected = 10.0 * 10.0 / (2.0 * a);  // 12.5 m
  ASSERT_GT(stop_x, 0.0) << "never stopped";
  const VehicleState stopped = ego.state();
  double max_v = 0.0, max_drift = 0.0;
  for (int i = 0; i < 500; ++i) {
    ego.SetControls({-a, 0.0});
    world.Step();
    max_v = std::max(max_v, std::abs(ego.state().speed));
    max_drift = std::max(max_drift, Distance(ego.state().position, stopped.position));
  }
  std::printf(
      "brake %.1f m/s^2 from 10 m/s: stopped after %.3f m (v^2/2a = %.3f m, %+.2f %%) at "
      "t = %.2f s; next 5 s: max |v| %.2e m/s, drift %.2e m\n",
      a, stop_x, expected, 100.0 * (stop_x - expected) / expected, stop_t, max_v, max_drift);
  EXPECT_NEAR(stop_x, expected, 0.1 * expected);
  EXPECT_LT(max_v, 0.05);
  EXPECT_LT(max_drift, 0.05);
}

TEST(BulletWorld, CoastingCarSlowsDownAndHolds) {
  // accel 0 means "keep speed"; rolling resistance and drag are compensated, so a coasting car
  // only stops under a braking command; at standstill accel 0 holds it
  BulletWorld world;
  RaycastVehicle& ego = world.AddEgo(VehicleParams{}, StartAt(0.0));
  for (int i = 0; i < 300; ++i) {
    ego.SetControls({0.0, 0.0});
    world.Step();
  }
  EXPECT_LT(std::abs(ego.state().speed), 1e-3);
  EXPECT_LT(Distance(ego.state().position, {0.0, 0.0}), 0.01);
}

TEST(BulletWorld, IdenticalRunsGiveBitIdenticalStates) {
  auto run = [] {
    BulletWorld world;
    RaycastVehicle& ego = world.AddEgo(VehicleParams{}, StartAt(8.0, 0.3));
    const int box = world.AddKinematicBox({4.5, 1.8}, 1.5, {{30.0, 20.0}, kPi});
    std::vector<VehicleState> out;
    for (int i = 0; i < 600; ++i) {
      const double t = world.time();
      ego.SetControls({std::sin(t), 0.3 * std::sin(0.7 * t)});
      world.SetKinematicPose(box, {{30.0 - 5.0 * t, 20.0}, kPi});
      world.Step();
      out.push_back(ego.state());
    }
    return out;
  };
  const auto a = run();
  const auto b = run();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].position.x, b[i].position.x) << i;
    ASSERT_EQ(a[i].position.y, b[i].position.y) << i;
    ASSERT_EQ(a[i].yaw, b[i].yaw) << i;
    ASSERT_EQ(a[i].speed, b[i].speed) << i;
    ASSERT_EQ(a[i].accel, b[i].accel) << i;
    ASSERT_EQ(a[i].yaw_rate, b[i].yaw_rate) << i;
  }
  EXPECT_GT(Distance(a.back().position, a.front().position), 10.0);  // it did move
}

// The ego drives east at 5 m/s toward a parked box whose rear is 10 m ahead of its front bumper
// (or that stands 3 m to its left).
std::vector<Contact> DriveTowardBox(double box_lateral) {
  BulletWorld world;
  VehicleParams p;
  RaycastVehicle& ego = world.AddEgo(p, StartAt(5.0));
  const double front = p.wheelbase_m + (p.length_m - p.rear_overhang_m - p.wheelbase_m);
  const int id = world.AddKinematicBox({4.5, 1.8}, 1.5, {{front + 10.0 + 2.25, box_lateral}, 0.0});
  EXPECT_EQ(id, 0);
  std::vector<Contact> all;
  for (int i = 0; i < 400; ++i) {
    ego.SetControls({0.0, 0.0});
    world.Step();
    for (const Contact& c : world.TakeContacts()) all.push_back(c);
  }
  return all;
}

TEST(BulletWorld, EgoDrivingIntoABoxProducesAContact) {
  const auto contacts = DriveTowardBox(0.0);
  ASSERT_FALSE(contacts.empty());
  const Contact& c = contacts.front();
  std::printf("first contact t = %.3f s at (%.2f, %.2f), depth %.3f m\n", c.t, c.point.x, c.point.y,
              c.depth);
  EXPECT_EQ(c.box_id, 0);
  EXPECT_NEAR(c.t, 2.0, 0.05);  // 10 m at 5 m/s
  EXPECT_GE(c.depth, 0.0);
  EXPECT_NEAR(c.point.y, 0.0, 0.95);
}

TEST(BulletWorld, EgoPassingBesideABoxProducesNoContact) {
  EXPECT_TRUE(DriveTowardBox(3.0).empty());
}

TEST(BulletWorld, RemovedBoxNoLongerCollides) {
  BulletWorld world;
  RaycastVehicle& ego = world.AddEgo(VehicleParams{}, StartAt(5.0));
  const int id = world.AddKinematicBox({4.5, 1.8}, 1.5, {{15.0, 0.0}, 0.0});
  world.RemoveKinematicBox(id);
  for (int i = 0; i < 400; ++i) {
    ego.SetControls({0.0, 0.0});
    world.Step();
  }
  EXPECT_TRUE(world.TakeContacts().empty());
  EXPECT_THROW(world.SetKinematicPose(id, {}), std::out_of_range);
}

TEST(BulletWorld, WheelPosesSitOnTheGroundAtTheAxles) {
  BulletWorld world;
  VehicleParams p;
  RaycastVehicle& ego = world.AddEgo(p, StartAt(0.0));
  world.Step();
  const auto w = ego.wheel_poses();
  const double xs[4] = {p.wheelbase_m, p.wheelbase_m, 0.0, 0.0};
  const double ys[4] = {p.track_m / 2, -p.track_m / 2, p.track_m / 2, -p.track_m / 2};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(w[i].x, xs[i], 1e-3) << i;
    EXPECT_NEAR(w[i].y, ys[i], 1e-3) << i;
    EXPECT_NEAR(w[i].z, p.wheel_radius_m, 2e-3) << i;
  }
  EXPECT_TRUE(ego.IsHealthy());
}

TEST(BulletWorld, NonFiniteCommandsAreIgnoredAndTheCarStaysHealthy) {
  BulletWorld world;
  RaycastVehicle& ego = world.AddEgo(VehicleParams{}, StartAt(5.0));
  for (int i = 0; i < 100; ++i) {
    ego.SetControls({std::nan(""), std::nan("")});
    world.Step();
  }
  EXPECT_TRUE(ego.IsHealthy());
  EXPECT_TRUE(IsFinite(ego.state()));
  EXPECT_NEAR(ego.state().speed, 5.0, 0.01);  // NaN accel acts as 0: keep speed
  EXPECT_DOUBLE_EQ(ego.state().steer, 0.0);
}

TEST(BulletWorld, SecondEgoAndBadParamsAreRejected) {
  BulletWorld world;
  VehicleParams bad;
  bad.mass_kg = -1.0;
  EXPECT_THROW(world.AddEgo(bad, StartAt(0.0)), std::invalid_argument);
  world.AddEgo(VehicleParams{}, StartAt(0.0));
  EXPECT_THROW(world.AddEgo(VehicleParams{}, StartAt(0.0)), std::logic_error);
}

}  // namespace
}  // namespace turnlab::vehicles
