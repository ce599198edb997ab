#include "common/bezier.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "common/angles.h"

namespace turnlab {
namespace {

TEST(Bezier, QuadraticKnownPointAndCurvature) {
  // B(0.5) = (P0 + 2 P1 + P2) / 4; B'(0.5) = (2, 0), B''= (0, -8): kappa = -16 / 8
  const BezierCurve c{{{0.0, 0.0}, {1.0, 2.0}, {2.0, 0.0}}};
  const Vec2 m = c.Evaluate(0.5);
  EXPECT_DOUBLE_EQ(m.x, 1.0);
  EXPECT_DOUBLE_EQ(m.y, 1.0);
  EXPECT_NEAR(c.Curvature(0.5), -2.0, 1e-12);
}

TEST(Bezier, InterpolatesEndPoints) {
  const BezierCurve c{{{1.0, 2.0}, {3.0, -1.0}, {4.0, 4.0}, {0.0, 5.0}, {-2.0, 1.0}}};
  EXPECT_EQ(c.Evaluate(0.0), c.control.front());
  const Vec2 e = c.Evaluate(1.0);
  EXPECT_NEAR(e.x, -2.0, 1e-15);
  EXPECT_NEAR(e.y, 1.0, 1e-15);
}

TEST(Bezier, EvaluateEqualsBernsteinSum) {
  const BezierCurve c{{{1.0, 2.0}, {3.0, -1.0}, {4.0, 4.0}, {0.0, 5.0}, {-2.0, 1.0}}};
  for (double tau : {0.0, 0.13, 0.5, 0.77, 1.0}) {
    double b[5];
    BernsteinBasis(4, tau, b);
    Vec2 sum;
    double total = 0.0;
    for (int k = 0; k <= 4; ++k) {
      EXPECT_NEAR(b[k], Bernstein(4, k, tau), 1e-15);
      sum += c.control[k] * b[k];
      total += b[k];
    }
    EXPECT_NEAR(total, 1.0, 1e-15);
    EXPECT_NEAR(Distance(sum, c.Evaluate(tau)), 0.0, 1e-13);
  }
}

TEST(Bezier, DerivativesMatchFiniteDifferences) {
  const BezierCurve c{{{1.0, 2.0}, {3.0, -1.0}, {4.0, 4.0}, {0.0, 5.0}, {-2.0, 1.0}}};
  const double h = 1e-4;
  for (int order = 1; order <= 3; ++order) {
    const BezierCurve d = c.Derivative(order);
    const BezierCurve lower = c.Derivative(order - 1);
    EXPECT_EQ(d.degree(), 4 - order);
    for (double tau : {0.2, 0.5, 0.9}) {
      const Vec2 fd = (lower.Evaluate(tau + h) - lower.Evaluate(tau - h)) / (2.0 * h);
      EXPECT_NEAR(Distance(fd, d.Evaluate(tau)), 0.0, 1e-6 * (1.0 + Norm(fd)))
          << "order " << order << " tau " << tau;
    }
  }
  EXPECT_EQ(c.Derivative(5).control.size(), 1u);
  EXPECT_EQ(c.Derivative(5).control[0], (Vec2{0.0, 0.0}));
}

TEST(Bezier, PointsLieInTheControlPointsConvexHull) {
  // property: for every direction d, d . B(tau) <= max_k d . P_k (support function of the hull)
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-10.0, 10.0), t01(0.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 1 + trial % 6;
    BezierCurve c;
    for (int k = 0; k <= n; ++k) c.control.push_back({u(rng), u(rng)});
    for (int i = 0; i < 20; ++i) {
      const Vec2 p = c.Evaluate(t01(rng));
      for (int j = 0; j < 64; ++j) {
        const Vec2 d = Heading(2.0 * kPi * j / 64);
        double support = -1e300;
        for (const Vec2& q : c.control) support = std::max(support, Dot(q, d));
        EXPECT_LE(Dot(p, d), support + 1e-12);
      }
    }
  }
}

TEST(Bezier, ToPathCarriesExactHeadingAndCurvature) {
  const BezierCurve c{{{0.0, 0.0}, {4.0, 0.0}, {8.0, 2.0}, {10.0, 6.0}, {10.0, 10.0}}};
  const Path path = c.ToPath(50);
  ASSERT_EQ(path.points().size(), 51u);
  for (int i = 0; i <= 50; ++i) {
    const double tau = i / 50.0;
    const Vec2 d = c.Derivative().Evaluate(tau);
    EXPECT_NEAR(path.points()[i].curvature, c.Curvature(tau), 1e-12);
    EXPECT_NEAR(path.points()[i].heading, std::atan2(d.y, d.x), 1e-12);
  }
  EXPECT_NEAR(path.points().front().heading, 0.0, 1e-12);
  EXPECT_NEAR(path.points().back().heading, kPi / 2, 1e-12);
}

TEST(Bezier, FixedSizeFormsEqualTheCurveMethodsBitForBit) {
  // the array forms used in the planner's inner loops must not change a single result
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  for (int trial = 0; trial < 50; ++trial) {
    std::array<Vec2, 6> p;
    for (Vec2& q : p) q = {u(rng), u(rng)};
    const BezierCurve c{{p.begin(), p.end()}};
    const std::array<Vec2, 5> d1 = DerivativeControl(p);
    const BezierCurve cd1 = c.Derivative(1);
    const BezierCurve cd2 = c.Derivative(2);
    for (int k = 0; k < 5; ++k) EXPECT_EQ(d1[k], cd1.control[k]);
    const std::array<Vec2, 4> d2 = DerivativeControl(d1);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(d2[k], cd2.control[k]);
    const std::array<Vec2, 6> pc = PowerCoefficients(p);
    const std::vector<Vec2> pv = c.PowerCoefficients();
    for (int k = 0; k < 6; ++k) EXPECT_EQ(pc[k], pv[k]);
    const std::array<Vec2, 4> p2 = PowerCoefficients(d2);
    const std::vector<Vec2> p2v = cd2.PowerCoefficients();
    for (double tau : {0.0, 0.05, 0.37, 0.5, 0.999, 1.0}) {
      EXPECT_EQ(EvaluatePower(pc, tau), EvaluatePower(pv, tau));
      EXPECT_EQ(EvaluatePower(p2, tau), EvaluatePower(p2v, tau));
    }
  }
}

TEST(Bezier, BinomialKnownValues) {
  EXPECT_EQ(Binomial(5, 2), 10.0);
  EXPECT_EQ(Binomial(8, 4), 70.0);
  EXPECT_EQ(Binomial(4, 0), 1.0);
  EXPECT_EQ(Binomial(4, 5), 0.0);
  EXPECT_EQ(Binomial(4, -1), 0.0);
}

}  // namespace
}  // namespace turnlab
