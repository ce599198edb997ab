#include "planner/icmp/quintic_speed.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace turnlab::planner {
namespace {

SpeedProblem Typical() {
  SpeedProblem p;
  p.v0 = 4.0;
  p.a0 = 0.0;
  p.length = 14.0;
  p.t_lo = 3.0;
  p.t_hi = 8.0;
  p.v_end_min = 2.0;
  p.v_end_max = std::sqrt(3.0 / 0.15);  // lateral limit at kappa(P_c) = 0.15
  p.curvature = CurvatureTable::FromFunction([](double s) { return s < 5.0 ? 0.03 * s : 0.15; },
                                             p.length, 0.5);
  return p;
}

// Dense independent check of every bound (1 ms grid), returning the largest excess.
double DenseViolation(const Quintic& q, const SpeedProblem& p, const SpeedLimits& l) {
  double worst = -1e300;
  const int n = std::max(10, static_cast<int>(q.duration / 1e-3));
  for (int k = 0; k <= n; ++k) {
    const double t = q.duration * k / n;
    const double v = q.Speed(t), a = q.Accel(t), j = q.Jerk(t);
    const double lat = v * v * p.curvature.BoundAt(q.Position(t));
    const double w = std::max({-v, v - l.v_max, l.a_min - a, a - l.a_max, l.jerk_min - j,
                               j - l.jerk_max, lat - l.a_lat_max});
    if (w > 1e-7 && w > worst) {
      std::cout << "t " << t << " v " << v << " a " << a << " j " << j << " lat " << lat << "\n";
    }
    worst = std::max(worst, w);
  }
  return worst;
}

TEST(QuinticSpeed, FitMeetsItsBoundaryConditions) {
  for (double T : {0.5, 2.0, 7.3, 15.0}) {
    const Quintic q = FitQuintic(4.2, -0.7, 23.0, T, 3.1);
    EXPECT_NEAR(q.Position(0.0), 0.0, 1e-9);
    EXPECT_NEAR(q.Speed(0.0), 4.2, 1e-9);
    EXPECT_NEAR(q.Accel(0.0), -0.7, 1e-9);
    EXPECT_NEAR(q.Position(T), 23.0, 1e-9);
    EXPECT_NEAR(q.Speed(T), 3.1, 1e-9);
    EXPECT_NEAR(q.Accel(T), 0.0, 1e-9);
  }
}

TEST(QuinticSpeed, RestToRestHasTheClassicCoefficients) {
  // s = L (10 x^3 - 15 x^4 + 6 x^5), x = t / T
  const double L = 12.0, T = 3.0;
  const Quintic q = FitQuintic(0.0, 0.0, L, T, 0.0);
  EXPECT_NEAR(q.a[3], 10 * L / std::pow(T, 3), 1e-12);
  EXPECT_NEAR(q.a[4], -15 * L / std::pow(T, 4), 1e-12);
  EXPECT_NEAR(q.a[5], 6 * L / std::pow(T, 5), 1e-12);
  // int jerk^2 = 720 L^2 / T^5 for the rest-to-rest minimum-jerk profile
  EXPECT_NEAR(JerkIntegral(q), 720 * L * L / std::pow(T, 5), 1e-9);
}

TEST(QuinticSpeed, ConstantSpeedHasZeroJerk) {
  const Quintic q = FitQuintic(6.0, 0.0, 18.0, 3.0, 6.0);
  EXPECT_NEAR(JerkIntegral(q), 0.0, 1e-20);
  EXPECT_NEAR(JerkOptimalEndSpeed(6.0, 0.0, 18.0, 3.0), 6.0, 1e-9);
}

TEST(QuinticSpeed, JerkIntegralEqualsQuadrature) {
  const Quintic q = FitQuintic(3.0, 0.8, 30.0, 5.5, 7.5);
  const int n = 20000;
  double sum = 0.0;  // Simpson
  for (int i = 0; i <= n; ++i) {
    const double t = q.duration * i / n;
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += w * q.Jerk(t) * q.Jerk(t);
  }
  sum *= q.duration / n / 3.0;
  EXPECT_NEAR(JerkIntegral(q), sum, 1e-9 * sum);
}

TEST(QuinticSpeed, JerkOptimalEndSpeedMinimisesTheJerkIntegral) {
  const double v = JerkOptimalEndSpeed(3.0, 0.5, 20.0, 4.0);
  const double j = JerkIntegral(FitQuintic(3.0, 0.5, 20.0, 4.0, v));
  EXPECT_LT(j, JerkIntegral(FitQuintic(3.0, 0.5, 20.0, 4.0, v + 0.05)));
  EXPECT_LT(j, JerkIntegral(FitQuintic(3.0, 0.5, 20.0, 4.0, v - 0.05)));
}

TEST(QuinticSpeed, TypicalApproachIsFeasibleAndMeetsItsConditions) {
  const SpeedProblem p = Typical();
  const SpeedOptions o;
  const SpeedResult r = SolveSpeed(p, PoolNormalisation({p}, o), o);
  ASSERT_EQ(r.status, SpeedStatus::kOk) << r.message;
  EXPECT_TRUE(r.check.feasible);
  EXPECT_NEAR(r.profile.Position(r.t_e), p.length, 1e-9);
  EXPECT_NEAR(r.profile.Accel(r.t_e), 0.0, 1e-9);
  EXPECT_NEAR(r.profile.Speed(0.0), p.v0, 1e-9);
  EXPECT_GE(r.t_e, p.t_lo);
  EXPECT_LE(r.t_e, p.t_hi);
  EXPECT_GE(r.v_end, p.v_end_min);
  EXPECT_LE(r.v_end, p.v_end_max);
  EXPECT_LE(DenseViolation(r.profile, p, o.limits), 1e-9);
}

TEST(QuinticSpeed, EveryReturnedProfileSatisfiesEveryBound) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const SpeedOptions o;
  int ok = 0, infeasible = 0;
  for (int trial = 0; trial < 300; ++trial) {
    SpeedProblem p;
    p.v0 = 10.0 * u01(rng);
    p.a0 = -1.0 + 2.0 * u01(rng);
    p.length = 5.0 + 30.0 * u01(rng);
    p.t_lo = 0.5 + 4.0 * u01(rng);
    p.t_hi = p.t_lo + 8.0 * u01(rng);
    const double kc = 0.02 + 0.2 * u01(rng);
    p.v_end_min = 2.0;
    p.v_end_max = std::min(o.limits.v_max, std::sqrt(o.limits.a_lat_max / kc));
    const double ramp = p.length * u01(rng);
    p.curvature = CurvatureTable::FromFunction(
        [&](double s) { return s < ramp ? kc * s / ramp : kc; }, p.length, 0.5);
    const SpeedResult r = SolveSpeed(p, PoolNormalisation({p}, o), o);
    if (r.status != SpeedStatus::kOk) {
      ++infeasible;
      EXPECT_NE(r.check.worst, SpeedConstraint::kNone) << "trial " << trial;
      EXPECT_FALSE(r.message.empty());
      continue;
    }
    ++ok;
    EXPECT_LE(DenseViolation(r.profile, p, o.limits), 1e-7)
        << "trial " << trial << " T " << r.t_e << " v " << r.v_end << " polished " << r.polished
        << " check " << CheckQuintic(r.profile, p, o.limits).score << " v0 " << p.v0 << " a0 "
        << p.a0 << " L " << p.length;
    EXPECT_NEAR(r.profile.Position(r.t_e), p.length, 1e-9);
    EXPECT_NEAR(r.profile.Accel(r.t_e), 0.0, 1e-9);
    EXPECT_GE(r.t_e, p.t_lo - 1e-12);
    EXPECT_LE(r.t_e, p.t_hi + 1e-12);
    EXPECT_GE(r.v_end, p.v_end_min - 1e-9);
    EXPECT_LE(r.v_end, p.v_end_max + 1e-9);
  }
  EXPECT_GE(ok, 100);  // the random cases are mostly feasible
  EXPECT_GE(infeasible, 1);
  std::cout << "feasible " << ok << ", infeasible " << infeasible << "\n";
}

TEST(QuinticSpeed, EmptyDurationWindowIsInfeasible) {
  SpeedProblem p = Typical();
  p.t_hi = p.t_lo - 0.5;
  const SpeedResult r = SolveSpeed(p, {}, {});
  EXPECT_EQ(r.status, SpeedStatus::kInfeasible);
  EXPECT_EQ(r.check.worst, SpeedConstraint::kDuration);
  EXPECT_NEAR(r.check.violation, 0.5, 1e-12);
}

TEST(QuinticSpeed, EmptyEndSpeedWindowIsInfeasible) {
  SpeedProblem p = Typical();
  p.v_end_max = 1.5;  // lateral limit below v_c,min = 2
  const SpeedResult r = SolveSpeed(p, {}, {});
  EXPECT_EQ(r.status, SpeedStatus::kInfeasible);
  EXPECT_EQ(r.check.worst, SpeedConstraint::kEndSpeed);
  EXPECT_NEAR(r.check.violation, 0.5, 1e-12);
}

TEST(QuinticSpeed, TooShortToSlowDownNamesTheFailingBound) {
  SpeedProblem p = Typical();
  p.v0 = 12.0;
  p.length = 6.0;  // 12 m/s to at most 4.5 m/s within 6 m in at least 2.5 s: must reverse
  const SpeedResult r = SolveSpeed(p, {}, {});
  EXPECT_EQ(r.status, SpeedStatus::kInfeasible);
  EXPECT_NE(r.check.worst, SpeedConstraint::kNone);
  EXPECT_GT(r.check.violation, 0.0);
  EXPECT_NE(r.message.find(ToString(r.check.worst)), std::string::npos) << r.message;
}

TEST(QuinticSpeed, AlphaTradesTimeAgainstJerk) {
  const SpeedProblem p = Typical();
  SpeedOptions o;
  const SpeedNormalisation n = PoolNormalisation({p}, o);
  o.alpha = 0.0;
  const SpeedResult fast = SolveSpeed(p, n, o);
  o.alpha = 0.5;
  const SpeedResult mid = SolveSpeed(p, n, o);
  o.alpha = 1.0;
  const SpeedResult smooth = SolveSpeed(p, n, o);
  ASSERT_EQ(fast.status, SpeedStatus::kOk);
  ASSERT_EQ(mid.status, SpeedStatus::kOk);
  ASSERT_EQ(smooth.status, SpeedStatus::kOk);
  // alpha = 0: the shortest feasible duration to the polish's resolution (COBYLA, 12 evaluations):
  // no (T, v) on a fine grid is feasible more than 0.05 s earlier
  double t_star = 1e300;
  for (double T = p.t_lo; T <= p.t_hi && t_star > 1e299; T += 0.002) {
    for (double v = p.v_end_min; v <= p.v_end_max; v += 0.01) {
      if (CheckQuintic(FitQuintic(p.v0, p.a0, p.length, T, v), p, o.limits).feasible) {
        t_star = T;
        break;
      }
    }
  }
  EXPECT_LE(fast.t_e, t_star + 0.05);
  EXPECT_GE(fast.t_e, t_star - 0.002);
  EXPECT_LT(fast.t_e, mid.t_e);
  EXPECT_LT(mid.t_e, smooth.t_e);
  EXPECT_GT(fast.jerk_integral, mid.jerk_integral);
  EXPECT_GT(mid.jerk_integral, smooth.jerk_integral);
  // alpha = 1 minimises the jerk integral over the grid of feasible (T, v*(T))
  for (int i = 0; i <= 20; ++i) {
    const double T = p.t_lo + (p.t_hi - p.t_lo) * i / 20;
    const double v =
        std::clamp(JerkOptimalEndSpeed(p.v0, p.a0, p.length, T), p.v_end_min, p.v_end_max);
    const Quintic q = FitQuintic(p.v0, p.a0, p.length, T, v);
    if (CheckQuintic(q, p, o.limits).feasible) {
      EXPECT_LE(smooth.jerk_integral, JerkIntegral(q) + 1e-6) << "T " << T;
    }
  }
}

TEST(QuinticSpeed, PooledNormalisationSpansTheCandidates) {
  // straight paths with a wide end-speed window: every grid point is feasible
  SpeedProblem a = Typical(), b = Typical();
  a.curvature = b.curvature = CurvatureTable{};
  a.v_end_max = b.v_end_max = 8.0;
  b.length = 20.0;
  b.t_lo = 3.5;
  b.t_hi = 9.0;
  const SpeedNormalisation n = PoolNormalisation({a, b});
  EXPECT_NEAR(n.time_min, 3.0, 1e-12);
  EXPECT_NEAR(n.time_max, 9.0, 1e-12);
  EXPECT_LT(n.jerk_min, n.jerk_max);
  const SpeedResult ra = SolveSpeed(a, n), rb = SolveSpeed(b, n);
  ASSERT_EQ(ra.status, SpeedStatus::kOk);
  ASSERT_EQ(rb.status, SpeedStatus::kOk);
  EXPECT_GE(ra.cost, 0.0);
  EXPECT_LE(ra.cost, 1.0);
  EXPECT_NEAR(SpeedCost(n.jerk_min, n.time_min, n, 0.5), 0.0, 1e-12);
  EXPECT_NEAR(SpeedCost(n.jerk_max, n.time_max, n, 0.5), 1.0, 1e-12);
  EXPECT_EQ(SpeedCost(5.0, 3.0, SpeedNormalisation{}, 0.5), 0.0);  // max == min: W = 0
}

TEST(QuinticSpeed, ExitRampEndsWithZeroAccelAtTheTargetSpeed) {
  const SpeedLimits lim;
  CurvatureTable k;  // straight exit
  const SpeedPlanResult r = PlanExitSpeed(4.0, 25.0, 8.0, k, lim);
  ASSERT_EQ(r.status, SpeedStatus::kOk) << r.message;
  EXPECT_NEAR(r.target_speed, 8.0, 1e-12);
  EXPECT_NEAR(r.plan.length(), 25.0, 1e-9);
  const MotionSample end = r.plan.At(r.plan.duration());
  EXPECT_NEAR(end.v, 8.0, 1e-9);
  EXPECT_NEAR(end.a, 0.0, 1e-9);
  const MotionSample start = r.plan.At(0.0);
  EXPECT_NEAR(start.v, 4.0, 1e-12);
  EXPECT_NEAR(start.a, 0.0, 1e-12);
  // ramp of 4 m/s: T = max(1.5 * 4 / 2, sqrt(6 * 4 / 4)) = 3 s, peak accel 2 m/s^2
  EXPECT_NEAR(r.plan.pieces[0].duration, 3.0, 1e-12);
  EXPECT_NEAR(r.plan.pieces[0].Accel(1.5), 2.0, 1e-9);
}

TEST(QuinticSpeed, ExitSpeedHonoursTheLateralLimit) {
  const SpeedLimits lim;
  const CurvatureTable k = CurvatureTable::FromFunction([](double) { return 0.12; }, 20.0, 1.0);
  const SpeedPlanResult r = PlanExitSpeed(3.0, 20.0, 10.0, k, lim);
  ASSERT_EQ(r.status, SpeedStatus::kOk) << r.message;
  EXPECT_NEAR(r.target_speed, std::sqrt(3.0 / 0.12), 1e-12);
  const SpeedPlanResult short_exit = PlanExitSpeed(3.0, 3.0, 10.0, CurvatureTable{}, lim);
  ASSERT_EQ(short_exit.status, SpeedStatus::kOk);
  EXPECT_LT(short_exit.target_speed, 10.0);  // only what fits in 3 m
  EXPECT_NEAR(short_exit.plan.length(), 3.0, 1e-6);
  const SpeedPlanResult slow = PlanExitSpeed(10.0, 2.0, 10.0, k, lim);
  EXPECT_EQ(slow.status, SpeedStatus::kInfeasible);
  EXPECT_EQ(slow.check.worst, SpeedConstraint::kStopDistance);
}

// `r` is one quintic within every bound that ends at station s with speed v and no acceleration.
void ExpectOneQuinticEndingAt(const SpeedPlanResult& r, double s, double v,
                              const SpeedLimits& lim) {
  ASSERT_EQ(r.status, SpeedStatus::kOk) << r.message;
  ASSERT_EQ(r.plan.pieces.size(), 1u);
  const Quintic& q = r.plan.pieces[0];
  EXPECT_NEAR(q.Position(q.duration), s, 1e-9);
  EXPECT_NEAR(q.Speed(q.duration), v, 1e-9);
  EXPECT_NEAR(q.Accel(q.duration), 0.0, 1e-9);
  EXPECT_LE(DenseViolation(q, SpeedProblem{}, lim), 1e-7);
}

TEST(QuinticSpeed, ComfortableStopEndsAtTheHoldStation) {
  const SpeedLimits lim;
  const SpeedPlanResult r = PlanComfortableStop(8.0, 0.0, 30.0, CurvatureTable{}, lim);
  ExpectOneQuinticEndingAt(r, 30.0, 0.0, lim);
  ASSERT_FALSE(r.plan.pieces.empty());
  const Quintic& q = r.plan.pieces[0];
  const MotionSample later = r.plan.At(q.duration + 5.0);  // stands afterwards
  EXPECT_NEAR(later.s, 30.0, 1e-9);
  EXPECT_NEAR(later.v, 0.0, 1e-9);
}

TEST(QuinticSpeed, StopTooShortIsInfeasibleWithTheFailingBound) {
  const SpeedLimits lim;
  // 15 m/s needs at least 15^2 / (2 * 3) = 37.5 m at a_min = -3 m/s^2
  const SpeedPlanResult r = PlanComfortableStop(15.0, 0.0, 20.0, CurvatureTable{}, lim);
  EXPECT_EQ(r.status, SpeedStatus::kInfeasible);
  EXPECT_TRUE(
      r.check.worst == SpeedConstraint::kAccelMin || r.check.worst == SpeedConstraint::kJerkMin ||
      r.check.worst == SpeedConstraint::kJerkMax || r.check.worst == SpeedConstraint::kSpeedMin)
      << ToString(r.check.worst);
  EXPECT_GT(r.check.violation, 0.0);
  const SpeedPlanResult standing = PlanComfortableStop(0.0, 0.0, 0.0, CurvatureTable{}, lim);
  EXPECT_EQ(standing.status, SpeedStatus::kOk);
  EXPECT_EQ(standing.plan.At(3.0).v, 0.0);
}

// The ICMP's YIELD approach (design.md, step 10): from 8 m/s down to the roll speed of 3.5 m/s
// exactly at 20 m, within every bound and without dipping below it; a slow-down too short for
// the comfortable deceleration is infeasible; a negative end speed is invalid input.
TEST(QuinticSpeed, ComfortableArrivalEndsAtItsSpeedAtTheStation) {
  const SpeedLimits lim;
  const SpeedPlanResult r = PlanComfortableArrival(8.0, 0.0, 20.0, 3.5, CurvatureTable{}, lim);
  ExpectOneQuinticEndingAt(r, 20.0, 3.5, lim);
  ASSERT_FALSE(r.plan.pieces.empty());
  const Quintic& q = r.plan.pieces[0];
  for (double t = 0.0; t <= q.duration; t += 0.05) EXPECT_GE(q.Speed(t), 3.5 - 1e-6) << t;
  EXPECT_EQ(PlanComfortableArrival(15.0, 0.0, 5.0, 3.5, CurvatureTable{}, lim).status,
            SpeedStatus::kInfeasible);
  EXPECT_EQ(PlanComfortableArrival(8.0, 0.0, 20.0, -1.0, CurvatureTable{}, lim).status,
            SpeedStatus::kInvalidInput);
}

TEST(QuinticSpeed, TrajectorySamplesTheProfileAlongThePath) {
  const Path path = Path::FromPolyline({{0.0, 0.0}, {10.0, 0.0}, {10.0, 30.0}});
  const SpeedProblem p = Typical();
  const SpeedResult r = SolveSpeed(p, PoolNormalisation({p}));
  ASSERT_EQ(r.status, SpeedStatus::kOk);
  SpeedPlan plan;
  plan.Append(r.profile);
  const SpeedPlanResult exit = PlanExitSpeed(r.v_end, 10.0, 8.0, CurvatureTable{}, {});
  ASSERT_EQ(exit.status, SpeedStatus::kOk);
  for (const Quintic& q : exit.plan.pieces) plan.Append(q);
  EXPECT_NEAR(plan.length(), p.length + 10.0, 1e-6);
  const Trajectory traj = SampleTrajectory(plan, path, 100.0, 0.1);
  ASSERT_FALSE(traj.empty());
  EXPECT_DOUBLE_EQ(traj.start_time(), 100.0);
  EXPECT_NEAR(traj.end_time(), 100.0 + plan.duration(), 1e-9);
  EXPECT_NEAR(traj.points.back().s, p.length + 10.0, 1e-6);
  for (std::size_t i = 1; i < traj.points.size(); ++i) {
    EXPECT_LE(traj.points[i].t - traj.points[i - 1].t, 0.1 + 1e-9);
    EXPECT_GE(traj.points[i].s, traj.points[i - 1].s - 1e-12);
  }
  // continuity at the joint P_c: speed and acceleration
  const MotionSample before = plan.At(r.t_e - 1e-9), after = plan.At(r.t_e + 1e-9);
  EXPECT_NEAR(before.v, after.v, 1e-6);
  EXPECT_NEAR(before.a, after.a, 1e-6);
}

TEST(SpeedNormalisation, FixedRangesAreTheSameWhateverTheOtherConflictPoints) {
  SpeedOptions o;
  o.normalisation = NormalisationMode::kFixed;
  o.jerk_range_m2ps5 = 20.0;
  o.time_range_s = 15.0;
  SpeedProblem a;
  a.v0 = 8.0;
  a.length = 30.0;
  a.t_lo = 3.0;
  a.t_hi = 12.0;
  a.v_end_min = 2.0;
  a.v_end_max = 10.0;
  SpeedProblem b = a;
  b.length = 60.0;
  const SpeedNormalisation one = Normalisation({a}, o), two = Normalisation({a, b}, o);
  EXPECT_EQ(one.jerk_max, two.jerk_max);
  EXPECT_EQ(one.time_max, two.time_max);
  // W_1 = int j^2 / 20, W_2 = T / 15 (eq. 16.a on fixed ranges)
  EXPECT_DOUBLE_EQ(SpeedCost(10.0, 6.0, one, 0.5), 0.5 * 10.0 / 20.0 + 0.5 * 6.0 / 15.0);
  // pooled ranges move with the other conflict point
  o.normalisation = NormalisationMode::kPooled;
  EXPECT_NE(Normalisation({a}, o).time_max, Normalisation({a, b}, o).time_max);
}

}  // namespace
}  // namespace turnlab::planner
