// Descriptive statistics and the two Wilcoxon rank tests that compare planners in the study
// (paper, Section 5.3: rank-sum test of PET, travel time and jerk per flow group).
//
// Conventions, stated once:
// - The tests are two-sided and follow R's wilcox.test with its defaults (exact = NULL,
//   correct = TRUE), so a result can be checked line by line against R:
//   * the exact null distribution is used when there are no ties (and, for the signed-rank
//     test, no zero differences) and every sample has fewer than 50 values;
//   * otherwise the normal approximation, with the tie correction of the variance and a
//     continuity correction of 0.5 toward the mean.
// - Ties are given average ranks. Values compare exactly (R's digits.rank = Inf): differences
//   computed in floating point that should be equal but differ in the last bit are not ties.
// - Non-finite values (NaN, +-inf) are dropped before ranking, as R does; a paired test drops
//   the pair. The number of values used is part of each result.
// - Bad input (an empty sample, paired samples of different lengths) throws
//   std::invalid_argument with a message naming the function and the sample.
#pragma once

#include <span>

namespace turnlab::eval {

/// Standard normal CDF Phi(z) = erfc(-z / sqrt(2)) / 2.
double NormalCdf(double z);

/// Descriptive statistics of one sample.
struct Summary {
  int n = 0;            // values used: all but the NaNs
  double mean = 0.0;    // arithmetic mean
  double sd = 0.0;      // sample standard deviation (divisor n - 1); NaN when n == 1
  double median = 0.0;  // middle value, mean of the two middle values when n is even
  double min = 0.0;     // smallest value
  double max = 0.0;     // largest value
  int n_nan = 0;        // NaN values skipped (not part of n)
};

/// Summarizes `values`, skipping NaNs (counted in n_nan). Infinite values are kept and
/// propagate into mean, sd and the extremes. Throws std::invalid_argument when no non-NaN
/// value is left.
Summary Summarize(std::span<const double> values);

/// Options shared by the rank tests, named after R's wilcox.test arguments.
struct RankTestOptions {
  bool allow_exact = true;            // false = R's exact = FALSE: always the normal approx.
  bool continuity_correction = true;  // R's correct: shift |statistic - mean| by 0.5
};

/// Wilcoxon rank-sum (Mann-Whitney) test of x against y.
struct RankSumResult {
  double w = 0.0;        // Wilcoxon's W: sum of the ranks of x in the pooled sample
  double u = 0.0;        // Mann-Whitney U of x: w - n_x (n_x + 1) / 2; R prints this as "W"
  double z = 0.0;        // standardized U of the normal approximation (tie and continuity
                         // corrected as configured); filled also when p is exact
  double p_value = 1.0;  // two-sided
  bool exact = false;    // p from the exact null distribution of U
  int n_x = 0;           // finite values of x used
  int n_y = 0;           // finite values of y used
};

/// Two-sided Wilcoxon rank-sum test of H0: x and y come from the same distribution.
/// Exact when no ties and n_x, n_y < 50 (and options.allow_exact); the exact distribution of U
/// is counted by dynamic programming over the ranks 1..n_x+n_y. Otherwise the normal
/// approximation with mean n_x n_y / 2 and variance
///   n_x n_y / 12 * (N + 1 - sum(t^3 - t) / (N (N - 1))),  N = n_x + n_y, t = tie-group sizes.
/// When that variance is zero (all values tied) z = 0 and p = 1. Throws std::invalid_argument
/// when x or y has no finite value.
RankSumResult WilcoxonRankSum(std::span<const double> x, std::span<const double> y,
                              const RankTestOptions& options = {});

/// Wilcoxon signed-rank test of paired samples.
struct SignedRankResult {
  double v = 0.0;        // sum of the ranks of |d| over the positive differences d = x - y
  double z = 0.0;        // standardized V of the normal approximation (tie and continuity
                         // corrected as configured); filled also when p is exact
  double p_value = 1.0;  // two-sided
  bool exact = false;    // p from the exact null distribution of V
  int n = 0;             // non-zero finite differences used
  int n_zero = 0;        // zero differences dropped
};

/// Two-sided Wilcoxon signed-rank test of H0: the differences x[i] - y[i] are symmetric about
/// zero. Pairs with a non-finite value or difference are dropped, zero differences are dropped
/// (R's behaviour), |d| get average ranks. Exact when no ties, no zero differences and n < 50
/// (and options.allow_exact); otherwise the normal approximation with mean n (n + 1) / 4 and
/// variance n (n + 1) (2n + 1) / 24 - sum(t^3 - t) / 48. When every difference is zero (n = 0)
/// v = 0, z = 0 and p = 1. Throws std::invalid_argument when x and y have different lengths,
/// are empty, or have no pair with finite values.
SignedRankResult WilcoxonSignedRank(std::span<const double> x, std::span<const double> y,
                                    const RankTestOptions& options = {});

}  // namespace turnlab::eval
