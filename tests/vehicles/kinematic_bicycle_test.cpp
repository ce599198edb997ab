#include "vehicles/kinematic_bicycle.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/angles.h"

namespace turnlab::vehicles {
namespace {

TEST(KinematicBicycle, StraightLineCoversVtPlusHalfAtSquared) {
  VehicleParams p;
  VehicleState s;
  s.position = {1.0, 2.0};
  s.yaw = DegToRad(30.0);
  s.speed = 5.0;
  const VehicleState out = StepKinematicBicycle(s, {1.0, 0.0}, p, 2.0);
  const double d = 5.0 * 2.0 + 0.5 * 1.0 * 4.0;  // 12 m
  EXPECT_NEAR(out.position.x, 1.0 + d * std::cos(DegToRad(30.0)), 1e-12);
  EXPECT_NEAR(out.position.y, 2.0 + d * std::sin(DegToRad(30.0)), 1e-12);
  EXPECT_DOUBLE_EQ(out.speed, 7.0);
  EXPECT_DOUBLE_EQ(out.accel, 1.0);
  EXPECT_DOUBLE_EQ(out.t, 2.0);
  EXPECT_DOUBLE_EQ(out.yaw_rate, 0.0);
}

TEST(KinematicBicycle, ConstantSteerDrivesCircleOfRadiusLOverTanDelta) {
  VehicleParams p;
  const double delta = 0.3;
  const double radius = p.wheelbase_m / std::tan(delta);  // 9.04 m
  VehicleState s;
  s.speed = 4.0;
  s.steer = delta;
  // a quarter circle in 100 steps: from (0, 0) heading east to (R, R) heading north
  const double quarter_time = 0.5 * kPi * radius / 4.0;
  for (int i = 0; i < 100; ++i) s = StepKinematicBicycle(s, {0.0, delta}, p, quarter_time / 100);
  EXPECT_NEAR(s.position.x, radius, 1e-9);
  EXPECT_NEAR(s.position.y, radius, 1e-9);
  EXPECT_NEAR(s.yaw, 0.5 * kPi, 1e-12);
  EXPECT_NEAR(s.yaw_rate, 4.0 / radius, 1e-12);
  EXPECT_DOUBLE_EQ(s.steer, delta);
}

TEST(KinematicBicycle, SteeringMovesAtMostAtTheRateLimitAndStopsAtTheClamp) {
  VehicleParams p;  // 0.7 rad/s, 35 deg
  VehicleState s;
  s.speed = 3.0;
  s = StepKinematicBicycle(s, {0.0, 0.5}, p, 0.1);
  EXPECT_NEAR(s.steer, 0.07, 1e-12);
  s = StepKinematicBicycle(s, {0.0, -0.5}, p, 0.05);
  EXPECT_NEAR(s.steer, 0.035, 1e-12);
  for (int i = 0; i < 30; ++i) s = StepKinematicBicycle(s, {0.0, 2.0}, p, 0.1);
  EXPECT_DOUBLE_EQ(s.steer, p.max_steer_rad);
}

TEST(KinematicBicycle, RampedSteeringIntegratesLikeFineSteps) {
  // one 0.5 s step with the steering ramping must match 5000 tiny steps
  VehicleParams p;
  VehicleState a;
  a.speed = 8.0;
  VehicleState b = a;
  a = StepKinematicBicycle(a, {-1.0, 0.3}, p, 0.5);
  for (int i = 0; i < 5000; ++i) b = StepKinematicBicycle(b, {-1.0, 0.3}, p, 0.5 / 5000);
  EXPECT_NEAR(a.position.x, b.position.x, 1e-6);
  EXPECT_NEAR(a.position.y, b.position.y, 1e-6);
  EXPECT_NEAR(a.yaw, b.yaw, 1e-6);
  EXPECT_NEAR(a.steer, 0.3, 1e-12);  // reached after 0.43 s
}

TEST(KinematicBicycle, BrakingStopsAtVSquaredOverTwoAAndNeverReverses) {
  VehicleParams p;
  VehicleState s;
  s.speed = 10.0;
  s = StepKinematicBicycle(s, {-4.0, 0.0}, p, 5.0);  // stops after 2.5 s
  EXPECT_DOUBLE_EQ(s.speed, 0.0);
  EXPECT_DOUBLE_EQ(s.accel, 0.0);
  EXPECT_NEAR(s.position.x, 12.5, 1e-12);
  s = StepKinematicBicycle(s, {-4.0, 0.0}, p, 1.0);
  EXPECT_NEAR(s.position.x, 12.5, 1e-12);
}

TEST(KinematicBicycle, AccelerationIsClampedToTheLimits) {
  VehicleParams p;  // +3 / -8 m/s^2
  VehicleState s;
  s.speed = 10.0;
  EXPECT_DOUBLE_EQ(StepKinematicBicycle(s, {10.0, 0.0}, p, 1.0).speed, 13.0);
  EXPECT_DOUBLE_EQ(StepKinematicBicycle(s, {-20.0, 0.0}, p, 1.0).speed, 2.0);
}

}  // namespace
}  // namespace turnlab::vehicles
