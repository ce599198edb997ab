#include "eval/statistics.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace turnlab::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// R's wilcox.test uses the exact distribution when every sample has fewer values than this.
constexpr std::size_t kExactLimit = 50;

std::vector<double> Finite(std::span<const double> values) {
  std::vector<double> out;
  out.reserve(values.size());
  for (const double v : values) {
    if (std::isfinite(v)) out.push_back(v);
  }
  return out;
}

/// Average ranks (1-based) of `values` and the sum over tie groups of t^3 - t.
struct Ranking {
  std::vector<double> rank;
  double tie_sum = 0.0;  // sum(t^3 - t) over groups of t equal values
  bool ties = false;
};

Ranking Rank(const std::vector<double>& values) {
  const std::size_t n = values.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  Ranking r;
  r.rank.assign(n, 0.0);
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i + 1;
    while (j < n && values[order[j]] == values[order[i]]) ++j;
    // positions i..j-1 (0-based) hold ranks i+1..j: their average is (i + 1 + j) / 2
    const double average = 0.5 * static_cast<double>(i + 1 + j);
    for (std::size_t k = i; k < j; ++k) r.rank[order[k]] = average;
    const double t = static_cast<double>(j - i);
    if (j - i > 1) {
      r.ties = true;
      r.tie_sum += t * t * t - t;
    }
    i = j;
  }
  return r;
}

/// Standardized statistic of the normal approximation with R's continuity correction.
double ZScore(double statistic, double mean, double variance, bool continuity_correction) {
  const double diff = statistic - mean;
  if (!(variance > 0.0)) return 0.0;
  const double correction =
      continuity_correction ? (diff > 0.0 ? 0.5 : (diff < 0.0 ? -0.5 : 0.0)) : 0.0;
  return (diff - correction) / std::sqrt(variance);
}

/// Two-sided p of a standardized statistic: 2 min(Phi(z), 1 - Phi(z)).
double TwoSidedNormalP(double z) { return std::erfc(std::abs(z) / std::sqrt(2.0)); }

/// Two-sided exact p from the null counts of an integer statistic (index = value), R's rule:
/// the tail on the side of the observed value, doubled, capped at 1.
double TwoSidedExactP(const std::vector<double>& counts, long long observed, double mean) {
  const double total = std::accumulate(counts.begin(), counts.end(), 0.0);
  const long long last = static_cast<long long>(counts.size()) - 1;
  double tail = 0.0;
  if (static_cast<double>(observed) > mean) {
    for (long long s = std::max(observed, 0LL); s <= last; ++s) tail += counts[s];
  } else {
    for (long long s = 0; s <= std::min(observed, last); ++s) tail += counts[s];
  }
  return std::min(1.0, 2.0 * tail / total);
}

/// Null counts of the Mann-Whitney U for samples of m and n values: entry u is the number of
/// ways to choose m of the ranks 1..m+n whose sum minus m (m + 1) / 2 is u. Dynamic programming
/// over the ranks: f[k][s] = ways to pick k of the ranks seen so far with rank sum s.
std::vector<double> MannWhitneyCounts(std::size_t m, std::size_t n) {
  // the distribution is the same for (m, n) and (n, m): count with the smaller sample
  const std::size_t k_max = std::min(m, n);
  const std::size_t total = m + n;
  const std::size_t s_max = k_max * total - k_max * (k_max - 1) / 2;  // top k_max ranks
  std::vector<std::vector<double>> f(k_max + 1, std::vector<double>(s_max + 1, 0.0));
  f[0][0] = 1.0;
  for (std::size_t rank = 1; rank <= total; ++rank) {
    for (std::size_t k = std::min(rank, k_max); k >= 1; --k) {
      for (std::size_t s = s_max; s >= rank; --s) f[k][s] += f[k - 1][s - rank];
    }
  }
  const std::size_t offset = k_max * (k_max + 1) / 2;
  std::vector<double> counts(m * n + 1, 0.0);
  for (std::size_t u = 0; u <= m * n; ++u) counts[u] = f[k_max][u + offset];
  return counts;
}

/// Null counts of the signed-rank V for n non-zero differences: entry v is the number of
/// subsets of the ranks 1..n with sum v (each of the 2^n sign patterns equally likely).
std::vector<double> SignedRankCounts(std::size_t n) {
  const std::size_t s_max = n * (n + 1) / 2;
  std::vector<double> g(s_max + 1, 0.0);
  g[0] = 1.0;
  for (std::size_t rank = 1; rank <= n; ++rank) {
    for (std::size_t s = s_max; s >= rank; --s) g[s] += g[s - rank];
  }
  return g;
}

}  // namespace

double NormalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

Summary Summarize(std::span<const double> values) {
  Summary out;
  std::vector<double> v;
  v.reserve(values.size());
  for (const double x : values) {
    if (std::isnan(x)) {
      ++out.n_nan;
    } else {
      v.push_back(x);
    }
  }
  if (v.empty()) {
    throw std::invalid_argument("Summarize: no value that is not NaN (" +
                                std::to_string(out.n_nan) + " NaN)");
  }
  out.n = static_cast<int>(v.size());
  const double n = static_cast<double>(v.size());
  out.mean = std::accumulate(v.begin(), v.end(), 0.0) / n;
  // two-pass sample variance (divisor n - 1)
  double ss = 0.0;
  for (const double x : v) ss += (x - out.mean) * (x - out.mean);
  out.sd = v.size() > 1 ? std::sqrt(ss / (n - 1.0)) : kNaN;
  std::sort(v.begin(), v.end());
  out.min = v.front();
  out.max = v.back();
  const std::size_t mid = v.size() / 2;
  out.median = v.size() % 2 == 1 ? v[mid] : 0.5 * (v[mid - 1] + v[mid]);
  return out;
}

RankSumResult WilcoxonRankSum(std::span<const double> x, std::span<const double> y,
                              const RankTestOptions& options) {
  const std::vector<double> fx = Finite(x);
  const std::vector<double> fy = Finite(y);
  if (fx.empty()) {
    throw std::invalid_argument("WilcoxonRankSum: sample x has no finite value (" +
                                std::to_string(x.size()) + " given)");
  }
  if (fy.empty()) {
    throw std::invalid_argument("WilcoxonRankSum: sample y has no finite value (" +
                                std::to_string(y.size()) + " given)");
  }
  RankSumResult out;
  out.n_x = static_cast<int>(fx.size());
  out.n_y = static_cast<int>(fy.size());
  const double m = static_cast<double>(fx.size());
  const double n = static_cast<double>(fy.size());
  const double total = m + n;

  // pooled ranks; x first
  std::vector<double> pooled = fx;
  pooled.insert(pooled.end(), fy.begin(), fy.end());
  const Ranking r = Rank(pooled);
  out.w = std::accumulate(r.rank.begin(), r.rank.begin() + static_cast<long>(fx.size()), 0.0);
  out.u = out.w - m * (m + 1.0) / 2.0;

  // normal approximation: E[U] = m n / 2, Var[U] with the tie correction
  const double mean = m * n / 2.0;
  const double variance = m * n / 12.0 * ((total + 1.0) - r.tie_sum / (total * (total - 1.0)));
  out.z = ZScore(out.u, mean, variance, options.continuity_correction);

  out.exact = options.allow_exact && !r.ties && fx.size() < kExactLimit && fy.size() < kExactLimit;
  if (out.exact) {
    const std::vector<double> counts = MannWhitneyCounts(fx.size(), fy.size());
    out.p_value = TwoSidedExactP(counts, std::llround(out.u), mean);
  } else {
    out.p_value = variance > 0.0 ? TwoSidedNormalP(out.z) : 1.0;
  }
  return out;
}

SignedRankResult WilcoxonSignedRank(std::span<const double> x, std::span<const double> y,
                                    const RankTestOptions& options) {
  if (x.size() != y.size()) {
    throw std::invalid_argument("WilcoxonSignedRank: paired samples differ in length (x has " +
                                std::to_string(x.size()) + " values, y has " +
                                std::to_string(y.size()) + ")");
  }
  if (x.empty()) throw std::invalid_argument("WilcoxonSignedRank: empty samples");

  SignedRankResult out;
  std::vector<double> d;
  d.reserve(x.size());
  bool any_finite_pair = false;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double diff = x[i] - y[i];
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]) || !std::isfinite(diff)) continue;
    any_finite_pair = true;
    if (diff == 0.0) {
      ++out.n_zero;
    } else {
      d.push_back(diff);
    }
  }
  if (!any_finite_pair) {
    throw std::invalid_argument("WilcoxonSignedRank: no pair with finite values (" +
                                std::to_string(x.size()) + " pairs given)");
  }
  out.n = static_cast<int>(d.size());
  if (d.empty()) return out;  // every difference zero: no evidence either way, p = 1

  std::vector<double> magnitude(d.size());
  for (std::size_t i = 0; i < d.size(); ++i) magnitude[i] = std::abs(d[i]);
  const Ranking r = Rank(magnitude);
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (d[i] > 0.0) out.v += r.rank[i];
  }

  // normal approximation: E[V] = n (n + 1) / 4, Var[V] with the tie correction
  const double n = static_cast<double>(d.size());
  const double mean = n * (n + 1.0) / 4.0;
  const double variance = n * (n + 1.0) * (2.0 * n + 1.0) / 24.0 - r.tie_sum / 48.0;
  out.z = ZScore(out.v, mean, variance, options.continuity_correction);

  out.exact = options.allow_exact && !r.ties && out.n_zero == 0 && d.size() < kExactLimit;
  if (out.exact) {
    const std::vector<double> counts = SignedRankCounts(d.size());
    out.p_value = TwoSidedExactP(counts, std::llround(out.v), mean);
  } else {
    out.p_value = variance > 0.0 ? TwoSidedNormalP(out.z) : 1.0;
  }
  return out;
}

}  // namespace turnlab::eval
