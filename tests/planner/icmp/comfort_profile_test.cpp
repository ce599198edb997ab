// The fastest comfortable speed profile to D (planner/icmp/comfort_profile.h).
#include "planner/icmp/comfort_profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace turnlab::planner {
namespace {

// 45 m straight, a 20 m arc of radius 11.6 m (the nominal turn's peak curvature), 30 m straight
CurvatureTable Turn() {
  return CurvatureTable::FromFunction([](double s) { return s > 45.0 && s < 65.0 ? 0.086 : 0.0; },
                                      95.0, 0.25);
}

// The minimum time over the same stations without jerk bounds: forward-backward pass at a_max,
// a_min under the lateral limit and v_free.
double BangBangTime(double v0, double length, const CurvatureTable& k, double v_free,
                    const SpeedLimits& lim) {
  const int n = 4000;
  const double ds = length / n;
  std::vector<double> v(n + 1);
  for (int i = 0; i <= n; ++i) {
    const double kappa = k.BoundAt(i * ds);
    v[i] = kappa > 0.0 ? std::min(v_free, std::sqrt(lim.a_lat_max / kappa)) : v_free;
  }
  for (int i = n - 1; i >= 0; --i)
    v[i] = std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] - 2.0 * lim.a_min * ds));
  v[0] = std::min(v[0], v0);
  double t = 0.0;
  for (int i = 0; i < n; ++i) {
    v[i + 1] = std::min(v[i + 1], std::sqrt(v[i] * v[i] + 2.0 * lim.a_max * ds));
    t += 2.0 * ds / (v[i] + v[i + 1]);
  }
  return t;
}

TEST(ComfortProfile, BrakesLateForTheCurveAndAcceleratesOut) {
  const SpeedLimits lim;
  const SpeedPlanResult r = PlanComfortProfile(8.0, 0.0, 95.0, Turn(), 12.0, lim);
  ASSERT_EQ(r.status, SpeedStatus::kOk) << r.message;
  if (std::getenv("TURNLAB_PRINT_PROFILE")) {
    for (double t = 0.0; t < r.plan.duration(); t += 0.5) {
      const MotionSample m = r.plan.At(t);
      std::printf("t %.1f s %.1f v %.2f a %.2f j %.2f\n", t, m.s, m.v, m.a, m.jerk);
    }
  }
  const double v_curve = std::sqrt(lim.a_lat_max / 0.086);
  for (double t = 0.0; t <= r.plan.duration(); t += 0.05) {
    const MotionSample m = r.plan.At(t);
    if (m.s > 45.0 && m.s < 65.0) EXPECT_LE(m.v, v_curve + 1e-6) << "t " << t;
    EXPECT_GE(m.a, lim.a_min - 1e-9);
    EXPECT_LE(m.a, lim.a_max + 1e-9);
    EXPECT_GE(m.jerk, lim.jerk_min - 1e-9);
    EXPECT_LE(m.jerk, lim.jerk_max + 1e-9);
  }
  // late braking: still above the curve's speed 10 m before it, and out at the free speed
  const double t_before = TimeAtStation(r.plan, 35.0);
  EXPECT_GT(r.plan.At(t_before).v, v_curve + 0.5);
  EXPECT_GT(r.plan.At(r.plan.duration()).v, 11.0);
  // within 20 % of the minimum time of this motion without jerk bounds (the profile keeps
  // shares of the bounds in hand and half the jerk bounds, which eq. 16.a weighs squared)
  const double t_min = BangBangTime(8.0, 95.0, Turn(), 12.0, lim);
  EXPECT_LT(r.plan.duration(), 1.2 * t_min) << "minimum " << t_min;
}

TEST(ComfortProfile, MeetsTheCurveAtItsSpeedWithTheBrakeReleased) {
  const SpeedLimits lim;
  const SpeedPlanResult r = PlanComfortProfile(8.0, 0.0, 95.0, Turn(), 12.0, lim);
  ASSERT_EQ(r.status, SpeedStatus::kOk) << r.message;
  // the envelope keeps 5 % of a_lat,max in hand: the curve's speed is sqrt(0.95 a_lat / kappa);
  // braking into the arc at -b and releasing there would lose b^2 / (2 j) = 1.3 m/s in it
  const double v_curve = std::sqrt(0.95 * lim.a_lat_max / 0.086);
  const double t_in = TimeAtStation(r.plan, 45.0);
  EXPECT_GT(r.plan.At(t_in).a, -0.3) << "still braking at the arc";
  for (double t = t_in; t <= TimeAtStation(r.plan, 65.0); t += 0.05) {
    EXPECT_GT(r.plan.At(t).v, v_curve - 0.1) << "t " << t;
  }
}

TEST(ComfortProfile, BrakesForTheCurveAtTheShareItIsGiven) {
  // the ICMP's legible braking (planner.icmp.legible_brake_share): a driver who extrapolates the
  // ego's deceleration should not read the braking for the turn as a stop short of its lane
  const SpeedLimits lim;
  const auto hardest = [&](double share) {
    const SpeedPlanResult r = PlanComfortProfile(8.0, 0.0, 95.0, Turn(), 12.0, lim, share);
    EXPECT_EQ(r.status, SpeedStatus::kOk) << r.message;
    double a_min = 0.0;
    for (double t = 0.0; t <= r.plan.duration(); t += 0.05) a_min = std::min(a_min, r.plan.At(t).a);
    return a_min;
  };
  EXPECT_LT(hardest(kComfortBrakeShare), -0.7 * kComfortBrakeShare * -lim.a_min);
  EXPECT_GE(hardest(0.4), -0.4 * -lim.a_min - 1e-9);
  EXPECT_LT(hardest(0.4), -0.3 * -lim.a_min);
  EXPECT_EQ(PlanComfortProfile(8.0, 0.0, 95.0, Turn(), 12.0, lim, 0.0).status,
            SpeedStatus::kInvalidInput);
}

TEST(ComfortProfile, RejectsWhatItCannotDo) {
  const SpeedLimits lim;
  // a curve 3 m ahead at 12 m/s cannot be braked for within a_min
  const CurvatureTable sharp =
      CurvatureTable::FromFunction([](double s) { return s > 3.0 ? 0.2 : 0.0; }, 20.0, 0.25);
  const SpeedPlanResult r = PlanComfortProfile(12.0, 0.0, 20.0, sharp, 12.0, lim);
  EXPECT_EQ(r.status, SpeedStatus::kInfeasible);
  EXPECT_EQ(r.check.worst, SpeedConstraint::kLateral) << r.message;
  EXPECT_EQ(PlanComfortProfile(-1.0, 0.0, 20.0, {}, 12.0, lim).status, SpeedStatus::kInvalidInput);
  EXPECT_EQ(PlanComfortProfile(5.0, 0.0, 0.0, {}, 12.0, lim).status, SpeedStatus::kInvalidInput);
}

TEST(ComfortProfile, StartsFromStandstill) {
  const SpeedPlanResult r = PlanComfortProfile(0.0, 0.0, 30.0, {}, 10.0, SpeedLimits{});
  ASSERT_EQ(r.status, SpeedStatus::kOk) << r.message;
  EXPECT_GT(r.plan.At(r.plan.duration()).v, 8.0);
  EXPECT_NEAR(r.plan.length(), 30.0, 1.5);
}

TEST(ComfortProfile, TimeAtStationAndJerkIntegral) {
  SpeedPlan plan;
  Quintic q;  // s = t + t^3 / 6: jerk 1 over 2 s
  q.a = {0.0, 1.0, 0.0, 1.0 / 6.0, 0.0, 0.0};
  q.duration = 2.0;
  plan.Append(q);
  EXPECT_NEAR(TimeAtStation(plan, 1.0 + 1.0 / 6.0), 1.0, 1e-9);
  EXPECT_NEAR(JerkIntegralUntil(plan, 2.0), 2.0, 1e-12);
  EXPECT_NEAR(JerkIntegralUntil(plan, 0.5), 0.5, 1e-12);
  // past the end: the final speed (3 m/s) on
  EXPECT_NEAR(TimeAtStation(plan, q.Position(2.0) + 3.0), 3.0, 1e-9);
  EXPECT_EQ(TimeAtStation(plan, 0.0), 0.0);
  EXPECT_NEAR(JerkIntegral(q), JerkIntegralUntil(plan, 2.0), 1e-9);
}

}  // namespace
}  // namespace turnlab::planner
