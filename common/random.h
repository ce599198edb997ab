// A seeded random stream with its own distributions (xoshiro256** and inverse-transform or
// Box-Muller draws), so that a seed gives the same numbers with any standard library. Every
// random draw in turnlab comes from a stream passed in explicitly.
#pragma once

#include <cstdint>
#include <string_view>

namespace turnlab {

class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed);

  /// An independent stream derived from this stream's seed and a label, so that adding draws
  /// in one part of the program does not shift the draws of another.
  RandomStream Fork(std::string_view label) const;

  std::uint64_t NextU64();
  /// Uniform in [0, 1).
  double Uniform();
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Standard normal.
  double Normal();
  double Normal(double mean, double sd) { return mean + sd * Normal(); }
  /// Exponential with the given mean (> 0).
  double Exponential(double mean);
  /// exp(N(mu, sigma)).
  double LogNormal(double mu, double sigma);
  /// True with probability p.
  bool Bernoulli(double p) { return Uniform() < p; }
  /// Uniform integer in [0, n), n > 0.
  std::uint64_t Index(std::uint64_t n);

  std::uint64_t seed() const { return seed_; }

 private:
  std::uint64_t seed_;
  std::uint64_t s_[4];
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

}  // namespace turnlab
