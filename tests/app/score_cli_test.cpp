// turnlab score RUN_DIR, run as a user would: re-scoring a run folder, --write, bad folders.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include "tests/app/cli_support.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using turnlab::testing::Cli;
using turnlab::testing::Result;
using turnlab::testing::Shell;
using turnlab::testing::Slurp;

class ScoreCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ =
        new fs::path(fs::temp_directory_path() / ("turnlab_score_cli_" + std::to_string(getpid())));
    fs::remove_all(*dir_);
    const Result r = Cli("run assets/scenarios/default.yaml --out " + (*dir_ / "run").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
  }
  static fs::path Copy(const std::string& name) {
    const fs::path d = *dir_ / name;
    fs::remove_all(d);
    fs::copy(*dir_ / "run", d);
    return d;
  }
  static inline fs::path* dir_ = nullptr;
};

TEST_F(ScoreCliTest, ScoreReproducesTheSummaryMetrics) {
  const Result r = Cli("score " + (*dir_ / "run").string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rescored = nlohmann::json::parse(r.output);
  const auto summary = nlohmann::json::parse(Slurp(*dir_ / "run" / "summary.json"));
  const auto& live = summary.at("metrics");
  for (const char* k : {"pet_vehicles", "severe_conflicts", "no_conflict", "crossed", "collision",
                        "pred_records", "pred_tp", "pred_fp", "pred_tn", "pred_fn"}) {
    EXPECT_EQ(rescored.at(k), live.at(k)) << k;
  }
  EXPECT_EQ(rescored.at("travel_time_s"), live.at("travel_time_s"));
  if (!live.at("pet_s").is_null()) {
    EXPECT_NEAR(rescored.at("pet_s").get<double>(), live.at("pet_s").get<double>(), 0.02);
  }
  EXPECT_NEAR(rescored.at("jerk_rms").get<double>(), live.at("jerk_rms").get<double>(), 2e-3);
}

TEST_F(ScoreCliTest, PlainOutputListsTheColumns) {
  const Result r = Cli("score " + (*dir_ / "run").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* k : {"pet_s", "travel_time_s", "jerk_mean", "jerk_sd", "ttc_min_s", "pred_tp"}) {
    EXPECT_NE(r.output.find(k), std::string::npos) << k;
  }
}

TEST_F(ScoreCliTest, WriteReplacesOnlyTheMetricsObject) {
  const fs::path d = Copy("write");
  auto summary = nlohmann::ordered_json::parse(Slurp(d / "summary.json"));
  summary["metrics"] = {{"stale", true}};
  std::ofstream(d / "summary.json", std::ios::trunc) << summary.dump(2);
  const Result r = Cli("score " + d.string() + " --write");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto after = nlohmann::ordered_json::parse(Slurp(d / "summary.json"));
  EXPECT_FALSE(after.at("metrics").contains("stale"));
  EXPECT_TRUE(after.at("metrics").contains("pet_s"));
  EXPECT_EQ(after.at("status"), summary.at("status"));
  EXPECT_EQ(after.at("drivers"), summary.at("drivers"));
}

TEST_F(ScoreCliTest, MalformedFolderExitsTwoWithFileAndLine) {
  const fs::path d = Copy("bad");
  std::ofstream(d / "drivers.csv", std::ios::trunc) << "t,track_id\n";
  const Result r = Cli("score " + d.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("drivers.csv:1: missing column lane"), std::string::npos) << r.output;
}

TEST_F(ScoreCliTest, MissingFolderExitsTwo) {
  const Result r = Cli("score " + (*dir_ / "nowhere").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("not a run folder"), std::string::npos) << r.output;
}

TEST_F(ScoreCliTest, FolderThatIsNotARunSaysSo) {
  const fs::path d = *dir_ / "not_a_run";
  fs::create_directories(d);
  std::ofstream(d / "notes.txt") << "hello\n";
  const Result r = Cli("score " + d.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("not a run folder (no summary.json"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("before scenario.yaml existed"), std::string::npos) << r.output;
}

TEST_F(ScoreCliTest, JsonWritesCountsAsIntegersAndNoRepresentationNoise) {
  const Result r = Cli("score " + (*dir_ / "run").string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto metrics = nlohmann::json::parse(r.output);
  for (const char* count : {"collisions", "planner_cycles", "pred_records", "crossed"}) {
    EXPECT_TRUE(metrics.at(count).is_number_integer()) << count << " = " << metrics.at(count);
  }
  EXPECT_TRUE(metrics.at("travel_time_s").is_number_float());
  // 1137 * 0.01 is written 11.37, not 11.370000000000001: no 16- or 17-digit numbers
  const std::string summary = Slurp(*dir_ / "run" / "summary.json");
  for (const std::string& text : {r.output, summary}) {
    EXPECT_EQ(text.find("0000000000"), std::string::npos) << text.substr(0, 400);
    EXPECT_EQ(text.find("9999999999"), std::string::npos) << text.substr(0, 400);
  }
}

}  // namespace
