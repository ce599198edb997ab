#include "world/signal.h"

#include <gtest/gtest.h>

#include <cmath>

namespace turnlab::world {
namespace {

SignalPlan Plan90() {  // the 90 s two-phase plan: 38 s green, 5 s yellow, 2 s all red per phase
  SignalPlan p;
  p.enabled = true;
  return p;
}

TEST(Signal, DisabledIsAlwaysGreen) {
  const SignalPlan p;
  for (double t : {0.0, 40.0, 60.0, 1e4}) {
    const SignalState s = p.StateAt(t);
    EXPECT_EQ(s.phase, SignalPhase::kGreen);
    EXPECT_TRUE(std::isinf(s.time_to_change_s));
  }
}

TEST(Signal, PhasesOfTheCycle) {
  const SignalPlan p = Plan90();
  EXPECT_EQ(p.StateAt(0.0).phase, SignalPhase::kGreen);
  EXPECT_EQ(p.StateAt(37.99).phase, SignalPhase::kGreen);
  EXPECT_EQ(p.StateAt(38.0).phase, SignalPhase::kYellow);
  EXPECT_EQ(p.StateAt(42.99).phase, SignalPhase::kYellow);
  EXPECT_EQ(p.StateAt(43.0).phase, SignalPhase::kRed);
  EXPECT_EQ(p.StateAt(89.99).phase, SignalPhase::kRed);
  EXPECT_EQ(p.StateAt(90.0).phase, SignalPhase::kGreen);
  const SignalState y = p.StateAt(40.0);
  EXPECT_NEAR(y.time_in_phase_s, 2.0, 1e-12);
  EXPECT_NEAR(y.time_to_change_s, 3.0, 1e-12);
  EXPECT_NEAR(y.time_to_green_s, 50.0, 1e-12);
  const SignalState g = p.StateAt(10.0);
  EXPECT_NEAR(g.time_to_change_s, 28.0, 1e-12);
  EXPECT_EQ(g.time_to_green_s, 0.0);
}

TEST(Signal, OffsetShiftsTheCycle) {
  SignalPlan p = Plan90();
  p.offset_s = 50.0;  // green starts at t = 50, so t = 0 is 40 s into the cycle: yellow
  EXPECT_EQ(p.StateAt(0.0).phase, SignalPhase::kYellow);
  EXPECT_NEAR(p.CycleTime(0.0), 40.0, 1e-12);
  EXPECT_EQ(p.StateAt(50.0).phase, SignalPhase::kGreen);
  EXPECT_EQ(p.StateAt(49.0).phase, SignalPhase::kRed);
}

TEST(Signal, ValidateCrossFieldRules) {
  SignalPlan p = Plan90();
  EXPECT_TRUE(p.Validate().empty());
  p.green_s = 85.0;
  ASSERT_EQ(p.Validate().size(), 1u);
  EXPECT_NE(p.Validate()[0].find("cycle_s"), std::string::npos);
  p = Plan90();
  p.offset_s = 90.0;
  ASSERT_EQ(p.Validate().size(), 1u);
  EXPECT_NE(p.Validate()[0].find("offset_s"), std::string::npos);
}

TEST(Signal, PhaseNames) {
  EXPECT_EQ(PhaseName(SignalPhase::kGreen), "green");
  EXPECT_EQ(PhaseName(SignalPhase::kYellow), "yellow");
  EXPECT_EQ(PhaseName(SignalPhase::kRed), "red");
}

TEST(Signal, CrossRoadMirrorsTheYellowAndAllRed) {
  // 90 s: A green [0, 38), yellow [38, 43), all red [43, 45); B green [45, 83), yellow
  // [83, 88), all red [88, 90)
  const SignalPlan p = Plan90();
  EXPECT_EQ(p.CrossStateAt(10.0).phase, SignalPhase::kRed);
  EXPECT_FALSE(p.CrossStateAt(10.0).all_red);
  EXPECT_TRUE(p.CrossStateAt(44.0).all_red);
  EXPECT_TRUE(p.StateAt(44.0).all_red);
  EXPECT_EQ(p.CrossStateAt(45.0).phase, SignalPhase::kGreen);
  EXPECT_NEAR(p.CrossStateAt(45.0).time_to_change_s, 38.0, 1e-12);
  EXPECT_FALSE(p.StateAt(60.0).all_red);
  EXPECT_EQ(p.CrossStateAt(83.0).phase, SignalPhase::kYellow);
  EXPECT_EQ(p.CrossStateAt(88.5).phase, SignalPhase::kRed);
  EXPECT_TRUE(p.CrossStateAt(88.5).all_red);
  EXPECT_TRUE(p.StateAt(88.5).all_red);
  EXPECT_NEAR(p.CrossStateAt(88.5).time_to_green_s, 46.5, 1e-12);
  EXPECT_EQ(SignalPlan{}.CrossStateAt(3.0).phase, SignalPhase::kRed);  // disabled
}

}  // namespace
}  // namespace turnlab::world
