#include "datasets/intent_eval.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "common/random.h"
#include "datasets/naturalistic_data.h"

namespace turnlab::datasets {
namespace {

// Preempts at a_c -1.0, -0.5, -0.2; yields at 0.1, 0.3 and one yield at -0.6 (a surprise).
std::vector<IntentSample> Samples() {
  return {{true, -1.0, -1.0}, {true, -0.5, -0.5}, {true, -0.2, -0.2},
          {false, 0.1, 0.1},  {false, 0.3, -0.3}, {false, -0.6, -0.6}};
}

TEST(IntentEval, PaperRuleAndPhysicalRuleCountByHand) {
  const IntentScore paper = ScoreRule(Samples(), -0.15, false);
  EXPECT_EQ(paper.records, 6);
  EXPECT_EQ(paper.tp, 3);  // -1.0, -0.5, -0.2 <= H
  EXPECT_EQ(paper.fp, 1);  // the yield at -0.6
  EXPECT_EQ(paper.tn, 2);
  EXPECT_EQ(paper.fn, 0);
  EXPECT_NEAR(paper.accuracy_pct, 500.0 / 6.0, 1e-9);
  EXPECT_DOUBLE_EQ(paper.recall_pct, 100.0);
  const IntentScore physical = ScoreRule(Samples(), -0.15, true);
  EXPECT_EQ(physical.fp, 2);  // the yield at ã_c = -0.3 too
}

TEST(IntentEval, MajorityBaselinePredictsTheCommonerOutcome) {
  std::vector<IntentSample> s = Samples();
  s.push_back({false, 1.0, 1.0});
  const IntentScore m = MajorityBaseline(s);
  EXPECT_EQ(m.tn, 4);
  EXPECT_EQ(m.fn, 3);
  EXPECT_DOUBLE_EQ(m.recall_pct, 0.0);
}

TEST(IntentEval, FitFindsTheSeparatingThresholdAndBracketsIt) {
  const ThresholdFit fit = FitThreshold(Samples(), false, 200, 7);
  // best accuracy 5/6 on every threshold in [-0.2, 0.1): the median candidate is -0.05
  EXPECT_NEAR(fit.accuracy_pct, 500.0 / 6.0, 1e-9);
  EXPECT_NEAR(fit.h, -0.05, 1e-9);
  EXPECT_LE(fit.lo, fit.h);
  EXPECT_GE(fit.hi, fit.h);
  EXPECT_EQ(fit.resamples, 200);
  const ThresholdFit again = FitThreshold(Samples(), false, 200, 7);
  EXPECT_EQ(again.lo, fit.lo);
  EXPECT_EQ(again.hi, fit.hi);
}

TEST(IntentEval, YieldCurveCountsYieldsPerPhysicalAccelerationBin) {
  const auto bins = YieldCurve(Samples(), {-0.55, 0.0});
  ASSERT_EQ(bins.size(), 3u);
  EXPECT_EQ(bins[0].records, 2);  // -1.0 (preempt), -0.6 (yield)
  EXPECT_EQ(bins[0].yields, 1);
  EXPECT_EQ(bins[1].records, 3);  // -0.5, -0.2 (preempts), -0.3 (yield)
  EXPECT_EQ(bins[1].yields, 1);
  EXPECT_EQ(bins[2].records, 1);  // 0.1
  EXPECT_EQ(bins[2].yields, 1);
  EXPECT_DOUBLE_EQ(bins[1].lo, -0.55);
}

TEST(IntentEval, LoadsScoredRowsOfTheClass) {
  const auto path = std::filesystem::temp_directory_path() / "intent_eval_test.csv";
  std::ofstream(path) << "control,preempt,scored,a_c,a_c_physical\n"
                         "permissive,1,1,-0.5,-0.6\n"
                         "permissive,0,0,,\n"
                         "stop,0,1,0.2,0.2\n";
  const auto permissive = LoadIntentSamples(path, "permissive");
  ASSERT_EQ(permissive.size(), 1u);
  EXPECT_TRUE(permissive[0].preempt);
  EXPECT_DOUBLE_EQ(permissive[0].a_c_physical, -0.6);
  EXPECT_EQ(LoadIntentSamples(path, "all").size(), 2u);
  EXPECT_THROW(LoadIntentSamples(path, "all_way_stop"), CsvError);
  std::filesystem::remove(path);
}

// n interactions with ã_c uniform on [lo, hi] whose drivers yield when ã_c exceeds a threshold
// drawn from N(mu, sigma), the driver model's rule.
std::vector<IntentSample> ThresholdDrivers(int n, double mu, double sigma, double lo, double hi,
                                           std::uint64_t seed) {
  RandomStream rng(seed);
  std::vector<IntentSample> out;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Uniform(lo, hi);
    const double h_i = rng.Normal(mu, sigma);
    out.push_back({!(x > h_i), 0.0, x});
  }
  return out;
}

TEST(IntentEval, ProbitFitRecoversTheThresholdDistribution) {
  const auto samples = ThresholdDrivers(4000, 1.2, 0.6, -3.0, 4.0, 11);
  const ProbitFit fit = FitYieldProbit(samples, 200, 3);
  EXPECT_NEAR(fit.mu, 1.2, 0.06);
  EXPECT_NEAR(fit.sigma, 0.6, 0.06);
  EXPECT_EQ(fit.records, 4000);
  EXPECT_LT(fit.mu_lo, fit.mu);
  EXPECT_GT(fit.mu_hi, fit.mu);
  EXPECT_LT(fit.sigma_lo, fit.sigma);
  EXPECT_GT(fit.sigma_hi, fit.sigma);
  EXPECT_LT(fit.mu_hi - fit.mu_lo, 0.2);
  EXPECT_EQ(fit.degenerate, 0);
  // the maximum: moving either parameter lowers the log-likelihood
  auto ll = [&](double mu, double sigma) {
    double s = 0.0;
    for (const auto& x : samples) {
      const double p = 0.5 * std::erfc(-(x.a_c_physical - mu) / sigma / std::sqrt(2.0));
      s += std::log(x.preempt ? 1.0 - p : p);
    }
    return s;
  };
  EXPECT_NEAR(ll(fit.mu, fit.sigma), fit.log_likelihood, 1e-6);
  for (const double d : {-0.01, 0.01}) {
    EXPECT_LT(ll(fit.mu + d, fit.sigma), fit.log_likelihood);
    EXPECT_LT(ll(fit.mu, fit.sigma + d), fit.log_likelihood);
  }
  // the paper's drivers, narrow and negative, too
  const ProbitFit paper = FitYieldProbit(ThresholdDrivers(3000, -0.15, 0.05, -0.5, 0.2, 5), 0, 1);
  EXPECT_NEAR(paper.mu, -0.15, 0.005);
  EXPECT_NEAR(paper.sigma, 0.05, 0.006);
  EXPECT_EQ(paper.mu_lo, paper.mu);  // no resamples: the interval is the estimate
}

TEST(IntentEval, ProbitBootstrapIsDeterministicPerSeed) {
  const auto samples = ThresholdDrivers(300, 0.5, 1.0, -3.0, 3.0, 2);
  const ProbitFit a = FitYieldProbit(samples, 100, 9);
  const ProbitFit b = FitYieldProbit(samples, 100, 9);
  const ProbitFit c = FitYieldProbit(samples, 100, 10);
  EXPECT_EQ(a.mu_lo, b.mu_lo);
  EXPECT_EQ(a.sigma_hi, b.sigma_hi);
  EXPECT_EQ(a.mu, c.mu);
  EXPECT_NE(a.mu_lo, c.mu_lo);
}

TEST(IntentEval, ProbitRefusesSamplesWithoutAFit) {
  auto message = [](const std::vector<IntentSample>& s) {
    try {
      FitYieldProbit(s, 10, 1);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({{true, 0, -1.0}}).find("at least 2"), std::string::npos);
  EXPECT_NE(message({{true, 0, -1.0}, {true, 0, 1.0}}).find("only preempts"), std::string::npos);
  // every yield above every preempt: sigma -> 0
  EXPECT_NE(message({{true, 0, -1.0}, {true, 0, 0.0}, {false, 0, 0.0}, {false, 0, 2.0}})
                .find("spread tends to 0"),
            std::string::npos);
  EXPECT_NE(message({{false, 0, -1.0}, {true, 0, 0.5}, {true, 0, 2.0}}).find("falls with"),
            std::string::npos);
  // overlapping, but the yields mostly below the preempts
  EXPECT_NE(message({{false, 0, -2.0},
                     {false, 0, -1.0},
                     {true, 0, -1.5},
                     {true, 0, 1.0},
                     {true, 0, 2.0},
                     {false, 0, 1.5}})
                .find("falls with"),
            std::string::npos);
  // one overlap is enough for a fit
  const ProbitFit fit =
      FitYieldProbit({{true, 0, -1.0}, {false, 0, -0.5}, {true, 0, 0.0}, {false, 0, 2.0}}, 50, 1);
  EXPECT_GT(fit.sigma, 0.0);
  EXPECT_GT(fit.degenerate, 0);  // resamples that lost the overlap
}

}  // namespace
}  // namespace turnlab::datasets
