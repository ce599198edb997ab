#include "common/polynomial.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace turnlab {
namespace {

Polynomial FromRoots(const std::vector<double>& roots, double lead = 1.0) {
  Polynomial p{lead};
  for (double r : roots) p = p * Polynomial{-r, 1.0};
  return p;
}

TEST(Polynomial, EvaluatesByHorner) {
  const Polynomial p{1.0, -2.0, 3.0};  // 1 - 2t + 3t^2
  EXPECT_DOUBLE_EQ(p(0.0), 1.0);
  EXPECT_DOUBLE_EQ(p(2.0), 9.0);
  EXPECT_DOUBLE_EQ(p(-1.0), 6.0);
}

TEST(Polynomial, DerivativeAndAntiderivativeAreInverse) {
  const Polynomial p{1.0, -2.0, 3.0, 0.5};
  const Polynomial d = p.Derivative();
  EXPECT_DOUBLE_EQ(d(2.0), -2.0 + 12.0 + 6.0);
  const Polynomial dd = p.Derivative(2);
  EXPECT_DOUBLE_EQ(dd(1.0), 6.0 + 3.0);
  const Polynomial back = d.Antiderivative();
  for (double t : {-1.0, 0.3, 2.0}) EXPECT_NEAR(back(t) + p(0.0), p(t), 1e-12);
  EXPECT_DOUBLE_EQ(p.Derivative(5)(3.0), 0.0);
}

TEST(Polynomial, IntegralOfSquareKnownAnswer) {
  // int_0^2 (1 + t)^2 dt = (27 - 1) / 3
  EXPECT_NEAR(IntegralOfSquare(Polynomial{1.0, 1.0}, 2.0), 26.0 / 3.0, 1e-12);
  // int_0^1 (t^2)^2 dt = 1/5
  EXPECT_NEAR(IntegralOfSquare(Polynomial{0.0, 0.0, 1.0}, 1.0), 0.2, 1e-15);
}

TEST(Polynomial, IntegralOfSquareMatchesQuadrature) {
  const Polynomial p{0.3, -1.2, 0.7, 0.05, -0.01};
  const double T = 3.7;
  const int n = 20000;
  double sum = 0.0;  // Simpson
  for (int i = 0; i <= n; ++i) {
    const double t = T * i / n;
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += w * p(t) * p(t);
  }
  sum *= T / n / 3.0;
  EXPECT_NEAR(IntegralOfSquare(p, T), sum, 1e-9 * std::abs(sum));
}

TEST(Polynomial, RootsOfKnownQuarticInInterval) {
  const auto roots = RealRootsInInterval(FromRoots({1.0, 2.0, 3.0, -0.5}), 0.0, 10.0);
  ASSERT_EQ(roots.size(), 3u);
  EXPECT_NEAR(roots[0], 1.0, 1e-12);
  EXPECT_NEAR(roots[1], 2.0, 1e-12);
  EXPECT_NEAR(roots[2], 3.0, 1e-12);
}

TEST(Polynomial, DoubleRootIsFoundOnce) {
  const auto roots = RealRootsInInterval(FromRoots({1.0, 1.0, 2.0}), -5.0, 5.0);
  ASSERT_EQ(roots.size(), 2u);
  EXPECT_NEAR(roots[0], 1.0, 1e-9);
  EXPECT_NEAR(roots[1], 2.0, 1e-12);
}

TEST(Polynomial, NoRealRootsGivesEmpty) {
  EXPECT_TRUE(RealRootsInInterval(Polynomial{1.0, 0.0, 1.0}, -10.0, 10.0).empty());
  EXPECT_TRUE(RealRootsInInterval(Polynomial{2.0}, -10.0, 10.0).empty());
  EXPECT_TRUE(RealRootsInInterval(Polynomial{-1.0, 1.0}, 2.0, 3.0).empty());
  const auto lin = RealRootsInInterval(Polynomial{-1.0, 1.0, 0.0}, 0.0, 3.0);  // trailing zero
  ASSERT_EQ(lin.size(), 1u);
  EXPECT_DOUBLE_EQ(lin[0], 1.0);
}

TEST(Polynomial, RandomQuarticsHaveTheirRootsFound) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> r{u(rng), u(rng), u(rng), u(rng)};
    std::sort(r.begin(), r.end());
    bool separated = true;
    for (int i = 1; i < 4; ++i) separated = separated && r[i] - r[i - 1] > 1e-3;
    if (!separated) continue;
    const double lead = u(rng);
    const auto found = RealRootsInInterval(FromRoots(r, lead), -6.0, 6.0);
    ASSERT_EQ(found.size(), 4u) << "trial " << trial;
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(found[i], r[i], 1e-8) << "trial " << trial;
  }
}

TEST(Polynomial, ExtremaOfCubicAtCriticalPoints) {
  const Polynomial p{0.0, -3.0, 0.0, 1.0};  // t^3 - 3t: max 2 at -1, min -2 at 1
  const PolynomialExtrema e = ExtremaInInterval(p, -1.5, 1.5);
  EXPECT_NEAR(e.max_value, 2.0, 1e-12);
  EXPECT_NEAR(e.argmax, -1.0, 1e-9);
  EXPECT_NEAR(e.min_value, -2.0, 1e-12);
  EXPECT_NEAR(e.argmin, 1.0, 1e-9);
  const PolynomialExtrema ends = ExtremaInInterval(p, 2.0, 3.0);  // monotone: at the ends
  EXPECT_DOUBLE_EQ(ends.min_value, 2.0);
  EXPECT_DOUBLE_EQ(ends.max_value, 18.0);
}

}  // namespace
}  // namespace turnlab
