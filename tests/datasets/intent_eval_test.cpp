#include "datasets/intent_eval.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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

}  // namespace
}  // namespace turnlab::datasets
