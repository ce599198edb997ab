// Table 1 of the paper (intention prediction) on recorded interactions: `turnlab intent eval`
// (docs/real-data.md). An oncoming driver is predicted to yield when its cooperative
// acceleration exceeds H and to preempt otherwise (paper §4.2), with the raw a_c of eq. 3 (the
// paper's rule) or the physical ã_c; the positive class is preempt.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace turnlab::datasets {

/// One scored interaction.
struct IntentSample {
  bool preempt = false;       // what the oncoming driver did
  double a_c = 0.0;           // [m/s^2] eq. 3 at the decision instant
  double a_c_physical = 0.0;  // [m/s^2] ã_c
};

struct IntentScore {
  int records = 0;
  int tp = 0, fp = 0, tn = 0, fn = 0;  // positive class preempt
  double accuracy_pct = 0.0;           // [%]
  double recall_pct = 0.0;             // [%] of the preempts predicted (0 when there are none)
};

/// The rule "yield when the acceleration > h" with a_c (physical false) or ã_c (true).
IntentScore ScoreRule(const std::vector<IntentSample>& samples, double h, bool physical);

/// Predicting the majority outcome for every record (preempt on a tie).
IntentScore MajorityBaseline(const std::vector<IntentSample>& samples);

/// One bin of the yield curve: the share of yields among the samples with lo < ã_c <= hi.
struct YieldBin {
  double lo = 0.0, hi = 0.0;  // [m/s^2]
  int records = 0;
  int yields = 0;
};

/// The yield curve over ã_c in bins between consecutive `edges` (ascending), plus one below the
/// first and one above the last edge (bins without samples included).
std::vector<YieldBin> YieldCurve(const std::vector<IntentSample>& samples,
                                 const std::vector<double>& edges);

/// The H that fits best and its bootstrap interval.
struct ThresholdFit {
  double h = 0.0;             // [m/s^2] median of the thresholds of highest accuracy
  double accuracy_pct = 0.0;  // [%] at h
  double lo = 0.0, hi = 0.0;  // [m/s^2] 5 % and 95 % quantiles of h over the resamples
  int resamples = 0;
};

/// Fits H over the midpoints between sorted distinct values (at least one sample), and refits
/// on `resamples` bootstrap resamples drawn from RandomStream(seed).
ThresholdFit FitThreshold(const std::vector<IntentSample>& samples, bool physical, int resamples,
                          std::uint64_t seed);

/// The driver model's threshold distribution fitted to recorded yields: an oncoming driver yields
/// when ã_c exceeds its threshold H_i ~ N(mu, sigma) (world::DriverParams, docs/design.md
/// "World"), so P(yield | ã_c) = Phi((ã_c - mu) / sigma), a probit in ã_c fitted by maximum
/// likelihood (the yield-delay rule is not in it).
struct ProbitFit {
  double mu = 0.0;              // [m/s^2]
  double sigma = 0.0;           // [m/s^2]
  double log_likelihood = 0.0;  // [nats] at (mu, sigma)
  int records = 0;
  int yields = 0;
  double mu_lo = 0.0, mu_hi = 0.0;  // [m/s^2] 5 % and 95 % quantiles over the resamples
  double sigma_lo = 0.0, sigma_hi = 0.0;
  int resamples = 0;   // bootstrap resamples drawn
  int degenerate = 0;  // of them without a fit (separated by ã_c, or falling with it), left out
};

/// Fits (mu, sigma) by Newton's method on the concave log-likelihood in (a, b) = (-mu / sigma,
/// 1 / sigma), then refits `resamples` bootstrap resamples drawn from RandomStream(seed). Throws
/// InputError when the samples have no fit: fewer than 2, all one outcome, every yield at or
/// above every preempt's ã_c (sigma -> 0), or a yield share that falls with ã_c.
ProbitFit FitYieldProbit(const std::vector<IntentSample>& samples, int resamples,
                         std::uint64_t seed);

/// The scored interactions of `path` (interactions.csv of `turnlab data import`) of class
/// `control` ("all": every class). Throws CsvError naming the file, line and column.
std::vector<IntentSample> LoadIntentSamples(const std::filesystem::path& path,
                                            const std::string& control);

}  // namespace turnlab::datasets
