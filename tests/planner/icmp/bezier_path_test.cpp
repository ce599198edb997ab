#include "planner/icmp/bezier_path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/angles.h"

namespace turnlab::planner {
namespace {

// The normal left turn of the brief: ego northbound, P_c in the oncoming lane, D westbound.
BezierPathRequest LeftTurn() {
  BezierPathRequest r;
  r.start = {2.75, -12.0};
  r.start_heading = kPi / 2;
  r.conflict_point = {-4.0, 1.0};
  r.destination = {-20.0, 2.75};
  r.exit_heading = kPi;
  return r;
}

internal::ApproachProblem Problem(const BezierPathRequest& r, const BezierPathOptions& o) {
  internal::ApproachProblem p;
  p.p0 = r.start;
  p.h0 = Heading(r.start_heading);
  p.pc = r.conflict_point;
  p.u = Normalized(r.destination - r.conflict_point);
  p.pinned_curvature = r.initial_curvature;
  p.q = BezierEnergyMatrix(4, o.w_velocity, o.w_acceleration, o.w_jerk);
  return p;
}

TEST(BezierEnergy, QuadraticKnownAnswers) {
  // B = tau^2 (1, 0): int |B'|^2 = int 4 tau^2 = 4/3, int |B''|^2 = 4, B''' = 0
  const BezierCurve c{{{0.0, 0.0}, {0.0, 0.0}, {1.0, 0.0}}};
  EXPECT_NEAR(BezierEnergy(c, 1.0, 0.0, 0.0), 4.0 / 3.0, 1e-12);
  EXPECT_NEAR(BezierEnergy(c, 0.0, 1.0, 0.0), 4.0, 1e-12);
  EXPECT_NEAR(BezierEnergy(c, 0.0, 0.0, 1.0), 0.0, 1e-12);
  // evenly spaced quartic on a line of length L: B' = L constant
  const BezierCurve line{{{0.0, 0.0}, {2.5, 0.0}, {5.0, 0.0}, {7.5, 0.0}, {10.0, 0.0}}};
  EXPECT_NEAR(BezierEnergy(line, 1.0, 1.0, 1.0), 100.0, 1e-9);
}

TEST(BezierPath, LeavesAlongTheEgoHeading) {
  const BezierPathResult r = PlanBezierPath(LeftTurn());
  ASSERT_EQ(r.status, PathStatus::kOk) << r.message;
  const Vec2 d = r.approach.control[1] - r.approach.control[0];
  EXPECT_NEAR(Cross(d, Heading(kPi / 2)), 0.0, 1e-12);
  EXPECT_GT(Dot(d, Heading(kPi / 2)), 0.0);
  EXPECT_NEAR(r.path.points().front().heading, kPi / 2, 1e-12);
  EXPECT_EQ(r.path.points().front().position, LeftTurn().start);
}

TEST(BezierPath, P3ConflictPointAndDestinationAreCollinear) {
  const BezierPathRequest q = LeftTurn();
  const BezierPathResult r = PlanBezierPath(q);
  ASSERT_EQ(r.status, PathStatus::kOk) << r.message;
  const Vec2 a = q.conflict_point - r.approach.control[3];
  const Vec2 b = q.destination - q.conflict_point;
  EXPECT_NEAR(Cross(a, b) / (Norm(a) * Norm(b)), 0.0, 1e-12);
  EXPECT_GT(Dot(a, b), 0.0);  // P_3 before P_c, D after: arrives heading toward D
  EXPECT_EQ(r.approach.control[4], q.conflict_point);
  EXPECT_GT(r.mu, 0.0);
  EXPECT_GT(r.lambda, 0.0);
}

TEST(BezierPath, AGivenConflictHeadingIsTheTangentAtPcOfBothSegments) {
  BezierPathRequest q = LeftTurn();
  q.conflict_heading = 0.75 * kPi;  // the turn's own tangent, not the ray toward D
  const BezierPathResult r = PlanBezierPath(q);
  ASSERT_EQ(r.status, PathStatus::kOk) << r.message;
  const Vec2 a = q.conflict_point - r.approach.control[3];
  EXPECT_NEAR(Cross(a, Heading(0.75 * kPi)) / Norm(a), 0.0, 1e-12);
  EXPECT_GT(Dot(a, Heading(0.75 * kPi)), 0.0);
  EXPECT_NEAR(AngleDiff(r.path.HeadingAt(r.conflict_station), 0.75 * kPi), 0.0, 1e-3);
  // and without it the tangent points at D, as before
  const BezierPathResult toward_d = PlanBezierPath(LeftTurn());
  const Vec2 b = LeftTurn().conflict_point - toward_d.approach.control[3];
  EXPECT_NEAR(Cross(b, LeftTurn().destination - LeftTurn().conflict_point), 0.0, 1e-9);
}

TEST(BezierPath, LeftTurnStaysWithinTheCurvatureBound) {
  const BezierPathOptions o;
  const BezierPathResult r = PlanBezierPath(LeftTurn(), o);
  ASSERT_EQ(r.status, PathStatus::kOk) << r.message;
  EXPECT_EQ(r.method, PathMethod::kClosedForm);
  EXPECT_LE(r.max_curvature, o.max_curvature);
  EXPECT_LE(r.path.MaxAbsCurvature(), o.max_curvature + 1e-12);
  EXPECT_GT(r.conflict_curvature, 0.0);  // turning left
}

TEST(BezierPath, NloptHonoursABoundTheClosedFormViolates) {
  BezierPathOptions o;
  const BezierPathResult free = PlanBezierPath(LeftTurn(), o);
  ASSERT_EQ(free.method, PathMethod::kClosedForm);
  o.max_curvature = 0.85 * free.approach_max_curvature;
  const BezierPathResult r = PlanBezierPath(LeftTurn(), o);
  EXPECT_EQ(r.method, PathMethod::kNlopt);
  EXPECT_LE(r.approach_max_curvature, o.max_curvature) << r.message;
  EXPECT_GT(r.objective, free.objective);  // the bound costs energy
  // structure preserved: P_1 on the heading ray, P_3 on the line P_c - D
  const Vec2 d = r.approach.control[1] - r.approach.control[0];
  EXPECT_NEAR(Cross(d, Heading(kPi / 2)), 0.0, 1e-12);
  EXPECT_GE(r.mu, o.min_handle_fraction * Distance(LeftTurn().start, LeftTurn().conflict_point));
  const Vec2 a = LeftTurn().conflict_point - r.approach.control[3];
  EXPECT_NEAR(Cross(Normalized(a), Normalized(LeftTurn().destination - LeftTurn().conflict_point)),
              0.0, 1e-12);
  if (r.exit_max_curvature <= o.max_curvature) {
    EXPECT_EQ(r.status, PathStatus::kOk);
  } else {
    EXPECT_EQ(r.status, PathStatus::kCurvatureBound);
  }
}

TEST(BezierPath, ImpossibleBoundIsReported) {
  BezierPathOptions o;
  o.max_curvature = 0.01;  // a 100 m radius cannot turn left within 15 m
  const BezierPathResult r = PlanBezierPath(LeftTurn(), o);
  EXPECT_NE(r.status, PathStatus::kOk);
  EXPECT_FALSE(r.message.empty());
}

TEST(BezierPath, ClosedFormIsTheMinimum) {
  const BezierPathOptions o;
  const BezierPathRequest q = LeftTurn();
  const BezierPathResult r = PlanBezierPath(q, o);
  ASSERT_EQ(r.method, PathMethod::kClosedForm);
  const internal::ApproachProblem p = Problem(q, o);
  const double z[4] = {r.mu, r.approach.control[2].x, r.approach.control[2].y, r.lambda};
  const double j0 = internal::ApproachObjective(p, z, nullptr);
  EXPECT_NEAR(j0, r.objective, 1e-9 * j0);
  for (int i = 0; i < 4; ++i) {
    for (double step : {-0.05, 0.05}) {
      double zp[4] = {z[0], z[1], z[2], z[3]};
      zp[i] += step;
      EXPECT_GT(internal::ApproachObjective(p, zp, nullptr), j0) << "var " << i;
    }
  }
  double g[4];
  internal::ApproachObjective(p, z, g);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(g[i], 0.0, 1e-9 * j0);
}

// Ceres GradientChecker style: central differences, relative error 1e-6.
void CheckGradients(const internal::ApproachProblem& p, std::vector<double> z) {
  const int n = p.num_vars();
  std::vector<double> g(n);
  internal::ApproachObjective(p, z.data(), g.data());
  const std::vector<double> taus{0.0, 0.1, 0.35, 0.6, 0.85, 1.0};
  std::vector<double> c(taus.size()), jac(taus.size() * n);
  internal::ApproachCurvatureConstraints(p, z.data(), taus, 0.2, c.data(), jac.data());
  for (int i = 0; i < n; ++i) {
    const double h = 1e-6 * std::max(1.0, std::abs(z[i]));
    std::vector<double> zp = z, zm = z;
    zp[i] += h;
    zm[i] -= h;
    const double fd = (internal::ApproachObjective(p, zp.data(), nullptr) -
                       internal::ApproachObjective(p, zm.data(), nullptr)) /
                      (2.0 * h);
    EXPECT_NEAR(g[i], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "objective var " << i;
    std::vector<double> cp(taus.size()), cm(taus.size());
    internal::ApproachCurvatureConstraints(p, zp.data(), taus, 0.2, cp.data(), nullptr);
    internal::ApproachCurvatureConstraints(p, zm.data(), taus, 0.2, cm.data(), nullptr);
    for (std::size_t t = 0; t < taus.size(); ++t) {
      const double fdc = (cp[t] - cm[t]) / (2.0 * h);
      EXPECT_NEAR(jac[t * n + i], fdc, 1e-6 * std::max(1.0, std::abs(fdc)))
          << "constraint tau " << taus[t] << " var " << i;
    }
  }
}

TEST(BezierPath, AnalyticGradientsMatchFiniteDifferences) {
  const BezierPathOptions o;
  BezierPathRequest q = LeftTurn();
  CheckGradients(Problem(q, o), {3.0, 1.5, -2.0, 4.0});
  q.initial_curvature = 0.04;
  CheckGradients(Problem(q, o), {3.0, 6.0, 4.0});
}

TEST(BezierPath, ExitSegmentIsG2AtTheConflictPoint) {
  const BezierPathRequest q = LeftTurn();
  const BezierPathResult r = PlanBezierPath(q);
  ASSERT_EQ(r.status, PathStatus::kOk) << r.message;
  EXPECT_EQ(r.exit.degree(), 5);
  EXPECT_EQ(r.exit.control.front(), q.conflict_point);
  const Vec2 t_in = r.approach.Derivative().Evaluate(1.0);
  const Vec2 t_out = r.exit.Derivative().Evaluate(0.0);
  EXPECT_NEAR(Cross(Normalized(t_in), Normalized(t_out)), 0.0, 1e-12);
  EXPECT_GT(Dot(t_in, t_out), 0.0);
  EXPECT_NEAR(r.approach.Curvature(1.0), r.exit.Curvature(0.0), 1e-12);
  EXPECT_NEAR(r.exit.Curvature(1.0), 0.0, 1e-12);  // straight exit lane
  const Vec2 t_end = r.exit.Derivative().Evaluate(1.0);
  EXPECT_NEAR(AngleDiff(std::atan2(t_end.y, t_end.x), q.exit_heading), 0.0, 1e-12);
  // the path: stations continuous, P_c at L_p, D at the end
  const auto& pts = r.path.points();
  for (std::size_t i = 1; i < pts.size(); ++i) {
    EXPECT_NEAR(pts[i].s - pts[i - 1].s, Distance(pts[i].position, pts[i - 1].position), 1e-9);
  }
  EXPECT_NEAR(Distance(r.path.PositionAt(r.conflict_station), q.conflict_point), 0.0, 1e-9);
  EXPECT_NEAR(Distance(pts.back().position, q.destination), 0.0, 1e-9);
  EXPECT_NEAR(r.path.CurvatureAt(r.conflict_station), r.conflict_curvature, 1e-9);
}

TEST(BezierPath, AnExitFromEarlyInTheTurnKeepsToTheBoundWithAnotherHandle) {
  // from the south edge of the default box to a lane-0 point 4 m before its nominal crossing,
  // with the turn's tangent there: the handle of least curvature rate bends the exit to
  // kappa 0.234 > 0.225; another handle keeps it within the bound
  BezierPathRequest r;
  r.start = {2.75, -11.5};
  r.start_heading = kPi / 2;
  r.initial_curvature = 0.0;
  r.conflict_point = {-2.75, -3.95};
  r.conflict_heading = 2.287320;
  r.destination = {-25.5, 2.75};
  r.exit_heading = kPi;
  const BezierPathOptions o;
  const BezierPathResult res = PlanBezierPath(r, o);
  ASSERT_EQ(res.status, PathStatus::kOk) << res.message;
  EXPECT_LE(res.exit_max_curvature, o.max_curvature);
  EXPECT_LE(res.path.MaxAbsCurvature(), o.max_curvature + 1e-9);
  // still G1 at P_c
  const double s_c = res.conflict_station;
  EXPECT_NEAR(AngleDiff(res.path.HeadingAt(s_c + 0.05), res.path.HeadingAt(s_c - 0.05)), 0.0, 0.02);
}

TEST(BezierPath, InitialCurvatureIsHonoured) {
  for (double k0 : {-0.05, 0.0, 0.03, 0.1}) {
    BezierPathRequest q = LeftTurn();
    q.initial_curvature = k0;
    const BezierPathResult r = PlanBezierPath(q);
    ASSERT_EQ(r.status, PathStatus::kOk) << r.message << " k0 " << k0;
    EXPECT_NEAR(r.approach.Curvature(0.0), k0, 1e-9);
    EXPECT_NEAR(r.path.points().front().curvature, k0, 1e-9);
    // the pinned optimum costs at least the free one
    EXPECT_GE(r.objective, PlanBezierPath(LeftTurn()).objective - 1e-9);
  }
}

TEST(BezierPath, RandomTurnsRespectTheirStructureAndBound) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(-6.0, -2.0), y(-1.0, 3.0), k(-0.02, 0.05);
  const BezierPathOptions o;
  int ok = 0;
  for (int trial = 0; trial < 40; ++trial) {
    BezierPathRequest q = LeftTurn();
    q.conflict_point = {x(rng), y(rng)};
    if (trial % 2) q.initial_curvature = k(rng);
    const BezierPathResult r = PlanBezierPath(q, o);
    if (r.status != PathStatus::kOk) continue;
    ++ok;
    EXPECT_LE(r.max_curvature, o.max_curvature);
    EXPECT_NEAR(Cross(Normalized(r.approach.control[1] - q.start), Heading(q.start_heading)), 0.0,
                1e-12);
    const Vec2 a = Normalized(q.conflict_point - r.approach.control[3]);
    EXPECT_NEAR(Cross(a, Normalized(q.destination - q.conflict_point)), 0.0, 1e-12);
    if (q.initial_curvature) {
      EXPECT_NEAR(r.approach.Curvature(0.0), *q.initial_curvature, 1e-9);
    }
  }
  EXPECT_GE(ok, 30);
}

TEST(BezierPath, RejectsInvalidInput) {
  BezierPathRequest q = LeftTurn();
  q.destination = q.conflict_point;
  EXPECT_EQ(PlanBezierPath(q).status, PathStatus::kInvalidInput);
  q = LeftTurn();
  q.start.x = std::nan("");
  EXPECT_EQ(PlanBezierPath(q).status, PathStatus::kInvalidInput);
  BezierPathOptions o;
  o.max_curvature = -1.0;
  EXPECT_EQ(PlanBezierPath(LeftTurn(), o).status, PathStatus::kInvalidInput);
  q = LeftTurn();
  q.initial_curvature = 0.5;  // beyond kappa_max
  EXPECT_EQ(PlanBezierPath(q).status, PathStatus::kInfeasible);
}

TEST(BezierPath, PrecomputedConstraintWeightsGiveIdenticalConstraints) {
  BezierPathRequest r = LeftTurn();
  r.initial_curvature = 0.05;
  const internal::ApproachProblem p = Problem(r, BezierPathOptions{});
  const std::vector<double> z{4.0, 6.0, 5.0};
  std::vector<double> taus;
  for (int i = 1; i <= 16; ++i) taus.push_back(i / 16.0);
  std::vector<double> g1(taus.size()), g2(taus.size()), j1(taus.size() * 3), j2(taus.size() * 3);
  internal::ApproachCurvatureConstraints(p, z.data(), taus, 0.2, g1.data(), j1.data());
  internal::ApproachCurvatureConstraints(p, z.data(), internal::QuarticDerivativeTable(taus), 0.2,
                                         g2.data(), j2.data());
  EXPECT_EQ(g1, g2);
  EXPECT_EQ(j1, j2);
}

TEST(BezierPath, EnergyMatrixIsLinearInTheWeightsWhateverWasAskedBefore) {
  // the matrices are cached per (degree, weights): asking in any order must give each its own
  for (int n : {4, 5, 4}) {
    const std::vector<double> q = BezierEnergyMatrix(n, 1.0, 2.0, 3.0);
    const std::vector<double> a = BezierEnergyMatrix(n, 1.0, 0.0, 0.0);
    const std::vector<double> b = BezierEnergyMatrix(n, 0.0, 1.0, 0.0);
    const std::vector<double> c = BezierEnergyMatrix(n, 0.0, 0.0, 1.0);
    ASSERT_EQ(q.size(), static_cast<std::size_t>((n + 1) * (n + 1)));
    for (std::size_t i = 0; i < q.size(); ++i) {
      EXPECT_NEAR(q[i], a[i] + 2.0 * b[i] + 3.0 * c[i], 1e-9 * (1.0 + std::abs(q[i])));
    }
  }
  // int_0^1 |B'|^2 of the straight quartic from (0,0) to (4,0) with even control points: B' = 4
  const BezierCurve line{{{0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}}};
  EXPECT_NEAR(BezierEnergy(line, 1.0, 0.0, 0.0), 16.0, 1e-12);
  EXPECT_NEAR(BezierEnergy(line, 0.0, 1.0, 1.0), 0.0, 1e-10);  // sums of terms ~1e3
}

}  // namespace
}  // namespace turnlab::planner
