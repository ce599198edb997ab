#include "eval/statistics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace turnlab::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Hollander & Wolfe (1973), p. 69: permeability constants of the human chorioamnion at term (x)
// and at 12-26 weeks (y). R's ?wilcox.test example.
const std::vector<double> kTermX = {0.80, 0.83, 1.89, 1.04, 1.45, 1.38, 1.91, 1.64, 0.73, 1.46};
const std::vector<double> kEarlyY = {1.15, 0.88, 0.90, 0.74, 1.21};

// Hollander & Wolfe (1973), p. 29: Hamilton depression scale factor IV before (x) and after (y)
// tranquilizer, nine patients. R's ?wilcox.test paired example.
const std::vector<double> kDepressionX = {1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30};
const std::vector<double> kDepressionY = {0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29};

// ---------------------------------------------------------------------------------------------
// normal CDF and descriptive statistics

TEST(NormalCdf, MatchesTabulatedValues) {
  EXPECT_DOUBLE_EQ(NormalCdf(0.0), 0.5);
  EXPECT_NEAR(NormalCdf(-1.0), 0.15865525393145707, 1e-15);
  EXPECT_NEAR(NormalCdf(1.959963984540054), 0.975, 1e-15);
  EXPECT_NEAR(NormalCdf(-8.0), 6.220960574271785e-16, 1e-27);  // tail keeps relative precision
}

TEST(Summarize, KnownSampleHasHandComputedMoments) {
  // mean 40 / 8 = 5; squared deviations 9+1+1+1+0+0+4+16 = 32; sd = sqrt(32 / 7)
  const std::vector<double> v = {2, 4, 4, 4, 5, 5, 7, 9};
  const Summary s = Summarize(v);
  EXPECT_EQ(s.n, 8);
  EXPECT_EQ(s.n_nan, 0);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_NEAR(s.sd, 2.138089935299395, 1e-14);
  EXPECT_DOUBLE_EQ(s.median, 4.5);
  EXPECT_DOUBLE_EQ(s.min, 2.0);
  EXPECT_DOUBLE_EQ(s.max, 9.0);
}

TEST(Summarize, SkipsAndCountsNaNs) {
  const std::vector<double> v = {kNaN, 3.0, 1.0, kNaN, 2.0};
  const Summary s = Summarize(v);
  EXPECT_EQ(s.n, 3);
  EXPECT_EQ(s.n_nan, 2);
  EXPECT_DOUBLE_EQ(s.mean, 2.0);
  EXPECT_DOUBLE_EQ(s.sd, 1.0);
  EXPECT_DOUBLE_EQ(s.median, 2.0);  // odd count: the middle value
}

TEST(Summarize, OneValueHasUndefinedSd) {
  const std::vector<double> v = {4.25};
  const Summary s = Summarize(v);
  EXPECT_EQ(s.n, 1);
  EXPECT_DOUBLE_EQ(s.mean, 4.25);
  EXPECT_DOUBLE_EQ(s.median, 4.25);
  EXPECT_TRUE(std::isnan(s.sd));
}

TEST(Summarize, EmptyOrAllNaNIsRejected) {
  EXPECT_THROW(Summarize(std::vector<double>{}), std::invalid_argument);
  EXPECT_THROW(Summarize(std::vector<double>{kNaN, kNaN}), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// rank-sum test

TEST(WilcoxonRankSum, HollanderWolfePermeabilityMatchesRExact) {
  // pooled order: 0.73x 0.74y 0.80x 0.83x 0.88y 0.90y 1.04x 1.15y 1.21y 1.38x 1.45x 1.46x 1.64x
  // 1.89x 1.91x; ranks of x = 1,3,4,7,10..15, sum 90; U = 90 - 10*11/2 = 35 (R: "W = 35").
  // R: wilcox.test(x, y) -> p-value = 0.2544. Exactly: P(U >= 35) = P(U <= 15) = 382 / C(15,5)
  // = 382 / 3003 (subsets of 5 ranks out of 15 with rank sum <= 30), doubled.
  const RankSumResult r = WilcoxonRankSum(kTermX, kEarlyY);
  EXPECT_TRUE(r.exact);
  EXPECT_EQ(r.n_x, 10);
  EXPECT_EQ(r.n_y, 5);
  EXPECT_DOUBLE_EQ(r.w, 90.0);
  EXPECT_DOUBLE_EQ(r.u, 35.0);
  EXPECT_NEAR(r.p_value, 2.0 * 382.0 / 3003.0, 1e-12);
  EXPECT_NEAR(r.p_value, 0.2544, 5e-5);
}

TEST(WilcoxonRankSum, SwappingTheSamplesMirrorsUAndKeepsP) {
  const RankSumResult a = WilcoxonRankSum(kTermX, kEarlyY);
  const RankSumResult b = WilcoxonRankSum(kEarlyY, kTermX);
  EXPECT_DOUBLE_EQ(b.u, 50.0 - a.u);   // U_x + U_y = n_x n_y
  EXPECT_DOUBLE_EQ(b.w, 120.0 - a.w);  // rank sums add up to 15*16/2
  EXPECT_NEAR(b.p_value, a.p_value, 1e-12);
  EXPECT_NEAR(b.z, -a.z, 1e-12);
}

TEST(WilcoxonRankSum, NormalApproximationWithoutTiesMatchesHandValue) {
  // exact = FALSE: E[U] = 10*5/2 = 25, Var[U] = 10*5*16/12 = 66.667 (no ties);
  // z = (35 - 25 - 0.5) / sqrt(66.667) = 1.163508; p = 2 (1 - Phi(z)) = 0.2446236
  RankTestOptions opt;
  opt.allow_exact = false;
  const RankSumResult r = WilcoxonRankSum(kTermX, kEarlyY, opt);
  EXPECT_FALSE(r.exact);
  EXPECT_NEAR(r.z, 1.1635076278220096, 1e-12);
  EXPECT_NEAR(r.p_value, 0.24462360512698333, 1e-12);

  // correct = FALSE: z = 10 / sqrt(66.667) = 1.224745, p = 0.2206714
  opt.continuity_correction = false;
  const RankSumResult c = WilcoxonRankSum(kTermX, kEarlyY, opt);
  EXPECT_NEAR(c.z, 10.0 / std::sqrt(200.0 / 3.0), 1e-12);
  EXPECT_NEAR(c.p_value, 2.0 * NormalCdf(-10.0 / std::sqrt(200.0 / 3.0)), 1e-12);
}

TEST(WilcoxonRankSum, TiesUseNormalApproximationWithTieCorrectedVariance) {
  // x = {1, 2, 2, 4}, y = {2, 3, 3, 5, 6}; pooled sorted: 1x 2x 2x 2y 3y 3y 4x 5y 6y
  // ranks: 1 -> 1; the three 2s share (2+3+4)/3 = 3; the two 3s share (5+6)/2 = 5.5; 4 -> 7;
  // 5 -> 8; 6 -> 9. W = 1 + 3 + 3 + 7 = 14, U = 14 - 4*5/2 = 4.
  // tie groups t = 3, 2: sum(t^3 - t) = 24 + 6 = 30; N = 9
  // Var[U] = 4*5/12 * (10 - 30 / (9*8)) = 15.972222, sd = 3.996526
  // z = (4 - 10 + 0.5) / 3.996526 = -1.376195; p = 2 Phi(-1.376195) = 0.1687612
  const std::vector<double> x = {1, 2, 2, 4};
  const std::vector<double> y = {2, 3, 3, 5, 6};
  const RankSumResult r = WilcoxonRankSum(x, y);
  EXPECT_FALSE(r.exact);
  EXPECT_DOUBLE_EQ(r.w, 14.0);
  EXPECT_DOUBLE_EQ(r.u, 4.0);
  EXPECT_NEAR(r.z, -5.5 / std::sqrt(15.972222222222223), 1e-12);
  EXPECT_NEAR(r.z, -1.3761951327766933, 1e-12);
  EXPECT_NEAR(r.p_value, 0.16876122858514953, 1e-12);
}

TEST(WilcoxonRankSum, AllValuesTiedGivesPOne) {
  const std::vector<double> x = {3, 3, 3};
  const std::vector<double> y = {3, 3};
  const RankSumResult r = WilcoxonRankSum(x, y);
  EXPECT_FALSE(r.exact);
  EXPECT_DOUBLE_EQ(r.u, 3.0);  // = n_x n_y / 2
  EXPECT_DOUBLE_EQ(r.z, 0.0);
  EXPECT_DOUBLE_EQ(r.p_value, 1.0);
}

TEST(WilcoxonRankSum, ExactPMatchesBruteForceEnumerationOfRankSplits) {
  // every way to assign m of the ranks 1..m+n to x, with R's two-sided rule
  auto brute = [](int m, int n, double u_obs) {
    const int total = m + n;
    long long le = 0, ge = 0, all = 0;
    for (unsigned mask = 0; mask < (1u << total); ++mask) {
      if (__builtin_popcount(mask) != m) continue;
      int rank_sum = 0;
      for (int i = 0; i < total; ++i) {
        if (mask & (1u << i)) rank_sum += i + 1;
      }
      const double u = rank_sum - m * (m + 1) / 2.0;
      ++all;
      if (u <= u_obs) ++le;
      if (u >= u_obs) ++ge;
    }
    const double tail = u_obs > m * n / 2.0 ? ge : le;
    return std::min(1.0, 2.0 * tail / static_cast<double>(all));
  };
  // distinct values in a scrambled order so that x gets a mix of ranks
  const std::vector<double> pool = {7.5,  1.25, 9.0, 3.5, 12.0, 0.5,
                                    4.75, 11.0, 2.0, 6.0, 8.25, 10.5};
  for (const auto& [m, n] :
       std::vector<std::pair<int, int>>{{3, 9}, {5, 7}, {6, 6}, {1, 4}, {8, 2}}) {
    const std::vector<double> x(pool.begin(), pool.begin() + m);
    const std::vector<double> y(pool.begin() + m, pool.begin() + m + n);
    const RankSumResult r = WilcoxonRankSum(x, y);
    ASSERT_TRUE(r.exact);
    EXPECT_NEAR(r.p_value, brute(m, n, r.u), 1e-12) << "m=" << m << " n=" << n << " U=" << r.u;
  }
}

TEST(WilcoxonRankSum, FiftyValuesOrMoreUseNormalApproximation) {
  std::vector<double> x, y;
  for (int i = 0; i < 50; ++i) x.push_back(2.0 * i);
  for (int i = 0; i < 10; ++i) y.push_back(2.0 * i + 1.0);
  EXPECT_FALSE(WilcoxonRankSum(x, y).exact);
  x.pop_back();  // 49 values: exact again (R's rule n < 50)
  EXPECT_TRUE(WilcoxonRankSum(x, y).exact);
}

TEST(WilcoxonRankSum, NonFiniteValuesAreDropped) {
  std::vector<double> x = kTermX;
  x.push_back(kNaN);
  x.push_back(kInf);
  std::vector<double> y = kEarlyY;
  y.insert(y.begin(), -kInf);
  const RankSumResult r = WilcoxonRankSum(x, y);
  EXPECT_EQ(r.n_x, 10);
  EXPECT_EQ(r.n_y, 5);
  EXPECT_DOUBLE_EQ(r.u, 35.0);
  EXPECT_NEAR(r.p_value, 2.0 * 382.0 / 3003.0, 1e-12);
}

TEST(WilcoxonRankSum, EmptySampleIsRejected) {
  const std::vector<double> none;
  const std::vector<double> nan_only = {kNaN};
  EXPECT_THROW(WilcoxonRankSum(none, kEarlyY), std::invalid_argument);
  EXPECT_THROW(WilcoxonRankSum(kTermX, none), std::invalid_argument);
  EXPECT_THROW(WilcoxonRankSum(kTermX, nan_only), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// signed-rank test

TEST(WilcoxonSignedRank, HollanderWolfeDepressionMatchesRExact) {
  // d = x - y = 0.952, -0.147, 1.022, 0.43, 0.62, 0.59, 0.49, -0.08, 0.01
  // ranks of |d|: 0.01 -> 1, 0.08 -> 2, 0.147 -> 3, 0.43 -> 4, 0.49 -> 5, 0.59 -> 6,
  // 0.62 -> 7, 0.952 -> 8, 1.022 -> 9; negatives hold ranks 2 and 3: V = 45 - 5 = 40.
  // R: wilcox.test(x, y, paired = TRUE) -> V = 40, p-value = 0.03906.
  // Exactly: P(V >= 40) = P(V <= 5) = #{subsets of 1..9 with sum <= 5} / 2^9
  //   sums 0:{} 1:{1} 2:{2} 3:{3},{1,2} 4:{4},{1,3} 5:{5},{1,4},{2,3} -> 10 / 512, doubled.
  const SignedRankResult r = WilcoxonSignedRank(kDepressionX, kDepressionY);
  EXPECT_TRUE(r.exact);
  EXPECT_EQ(r.n, 9);
  EXPECT_EQ(r.n_zero, 0);
  EXPECT_DOUBLE_EQ(r.v, 40.0);
  EXPECT_DOUBLE_EQ(r.p_value, 20.0 / 512.0);
  EXPECT_NEAR(r.p_value, 0.03906, 5e-6);
}

TEST(WilcoxonSignedRank, DepressionNormalApproximationMatchesHandValue) {
  // exact = FALSE: E[V] = 9*10/4 = 22.5, Var[V] = 9*10*19/24 = 71.25 (no ties)
  // z = (40 - 22.5 - 0.5) / sqrt(71.25) = 2.013986; p = 2 (1 - Phi(z)) = 0.04401098
  RankTestOptions opt;
  opt.allow_exact = false;
  const SignedRankResult r = WilcoxonSignedRank(kDepressionX, kDepressionY, opt);
  EXPECT_FALSE(r.exact);
  EXPECT_NEAR(r.z, 17.0 / std::sqrt(71.25), 1e-12);
  EXPECT_NEAR(r.p_value, 0.04401098401295146, 1e-12);
}

TEST(WilcoxonSignedRank, ZerosDroppedAndTiesCorrectTheVariance) {
  // d = x - y = 0, 1, -1, 2, 2, -3, 4 (integers: exact in floating point)
  // the zero is dropped: n = 6; |d| = 1, 1, 2, 2, 3, 4 -> ranks 1.5, 1.5, 3.5, 3.5, 5, 6
  // positives: d = 1 (1.5), 2 (3.5), 2 (3.5), 4 (6): V = 14.5
  // tie groups t = 2, 2: sum(t^3 - t) = 12; Var[V] = 6*7*13/24 - 12/48 = 22.75 - 0.25 = 22.5
  // z = (14.5 - 10.5 - 0.5) / sqrt(22.5) = 0.7378648; p = 2 (1 - Phi(z)) = 0.4605966
  const std::vector<double> x = {5, 3, 2, 7, 4, 1, 9};
  const std::vector<double> y = {5, 2, 3, 5, 2, 4, 5};
  const SignedRankResult r = WilcoxonSignedRank(x, y);
  EXPECT_FALSE(r.exact);
  EXPECT_EQ(r.n, 6);
  EXPECT_EQ(r.n_zero, 1);
  EXPECT_DOUBLE_EQ(r.v, 14.5);
  EXPECT_NEAR(r.z, 3.5 / std::sqrt(22.5), 1e-12);
  EXPECT_NEAR(r.p_value, 0.46059661870477137, 1e-12);
}

TEST(WilcoxonSignedRank, AZeroDifferenceAloneForcesNormalApproximation) {
  // d = 0, 1, 2, 3: no ties, but R drops the zero and leaves the exact path.
  // n = 3, V = 1 + 2 + 3 = 6, E[V] = 3, Var[V] = 3*4*7/24 = 3.5
  // z = (6 - 3 - 0.5) / sqrt(3.5) = 1.336306; p = 0.1814492
  const std::vector<double> x = {1, 2, 3, 4};
  const std::vector<double> y = {1, 1, 1, 1};
  const SignedRankResult r = WilcoxonSignedRank(x, y);
  EXPECT_FALSE(r.exact);
  EXPECT_EQ(r.n, 3);
  EXPECT_EQ(r.n_zero, 1);
  EXPECT_DOUBLE_EQ(r.v, 6.0);
  EXPECT_NEAR(r.p_value, 0.1814492077214204, 1e-12);
}

TEST(WilcoxonSignedRank, ExactPMatchesBruteForceEnumerationOfSigns) {
  // all 2^n sign patterns of the ranks 1..n, R's two-sided rule
  auto brute = [](int n, double v_obs) {
    long long le = 0, ge = 0;
    for (unsigned mask = 0; mask < (1u << n); ++mask) {
      int v = 0;
      for (int i = 0; i < n; ++i) {
        if (mask & (1u << i)) v += i + 1;
      }
      if (v <= v_obs) ++le;
      if (v >= v_obs) ++ge;
    }
    const double tail = v_obs > n * (n + 1) / 4.0 ? ge : le;
    return std::min(1.0, 2.0 * tail / static_cast<double>(1u << n));
  };
  const std::vector<double> d = {0.5, -1.5, 2.5, 3.5, -4.5, 5.5, 6.5, -7.5, 8.5, 9.5, 10.5, 11.5};
  for (const int n : {1, 3, 6, 9, 12}) {
    const std::vector<double> x(d.begin(), d.begin() + n);
    const std::vector<double> y(static_cast<std::size_t>(n), 0.0);
    const SignedRankResult r = WilcoxonSignedRank(x, y);
    ASSERT_TRUE(r.exact);
    EXPECT_NEAR(r.p_value, brute(n, r.v), 1e-12) << "n=" << n << " V=" << r.v;
  }
}

TEST(WilcoxonSignedRank, AllDifferencesZeroGivesPOne) {
  const std::vector<double> x = {1.5, 2.5, 3.5};
  const SignedRankResult r = WilcoxonSignedRank(x, x);
  EXPECT_EQ(r.n, 0);
  EXPECT_EQ(r.n_zero, 3);
  EXPECT_DOUBLE_EQ(r.v, 0.0);
  EXPECT_DOUBLE_EQ(r.p_value, 1.0);
}

TEST(WilcoxonSignedRank, PairsWithANonFiniteValueAreDropped) {
  std::vector<double> x = kDepressionX;
  std::vector<double> y = kDepressionY;
  x.push_back(kNaN);
  y.push_back(1.0);
  x.insert(x.begin(), 2.0);
  y.insert(y.begin(), kInf);
  const SignedRankResult r = WilcoxonSignedRank(x, y);
  EXPECT_EQ(r.n, 9);
  EXPECT_DOUBLE_EQ(r.v, 40.0);
  EXPECT_DOUBLE_EQ(r.p_value, 20.0 / 512.0);
}

TEST(WilcoxonSignedRank, MismatchedOrEmptyPairsAreRejected) {
  const std::vector<double> three = {1, 2, 3};
  const std::vector<double> two = {1, 2};
  const std::vector<double> none;
  const std::vector<double> nan_only = {kNaN};
  EXPECT_THROW(WilcoxonSignedRank(three, two), std::invalid_argument);
  EXPECT_THROW(WilcoxonSignedRank(none, none), std::invalid_argument);
  EXPECT_THROW(WilcoxonSignedRank(nan_only, nan_only), std::invalid_argument);
}

}  // namespace
}  // namespace turnlab::eval
