#include "world/idm.h"

#include <gtest/gtest.h>

namespace turnlab::world {
namespace {

TEST(Idm, FreeRoadAtDesiredSpeedHasZeroAccel) {
  const IdmParams p;
  EXPECT_NEAR(IdmAcceleration(p.desired_speed_mps, p.desired_speed_mps, kNoLeader, 0.0, p), 0.0,
              1e-12);
}

TEST(Idm, StandstillOnFreeRoadGivesMaxAccel) {
  const IdmParams p;
  EXPECT_DOUBLE_EQ(IdmAcceleration(0.0, p.desired_speed_mps, kNoLeader, 0.0, p), p.max_accel_mps2);
}

TEST(Idm, HalfDesiredSpeedKnownValue) {
  const IdmParams p;  // a [1 - (1/2)^4] = 0.9375
  EXPECT_NEAR(IdmAcceleration(p.desired_speed_mps / 2, p.desired_speed_mps, kNoLeader, 0.0, p),
              0.9375, 1e-12);
}

TEST(Idm, StandingBehindLeaderAtMinGapGivesZeroMinusFree) {
  const IdmParams p;  // v = 0, gap = s0: s* = s0, a [1 - 0 - 1] = 0
  EXPECT_NEAR(IdmAcceleration(0.0, p.desired_speed_mps, p.min_gap_m, 0.0, p), 0.0, 1e-12);
}

TEST(Idm, InteractionTermKnownValue) {
  const IdmParams p;
  // v = 10, leader 10 (dv = 0), gap 34: s* = 2 + 15 = 17, (17/34)^2 = 0.25
  const double free = 1.0 - std::pow(10.0 / 13.9, 4.0);
  EXPECT_NEAR(IdmAcceleration(10.0, 13.9, 34.0, 10.0, p), free - 0.25, 1e-12);
}

TEST(Idm, DecelerationIsClampedAtPhysicalLimit) {
  const IdmParams p;
  EXPECT_DOUBLE_EQ(IdmAcceleration(15.0, 13.9, 1.0, 0.0, p), -p.max_decel_mps2);
  EXPECT_DOUBLE_EQ(IdmAcceleration(5.0, 13.9, -1.0, 0.0, p), -p.max_decel_mps2);
}

}  // namespace
}  // namespace turnlab::world
