// turnlab peer sumo: the run folder of SUMO's left-turner, and its exits 2 (runs Debian's sumo).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/app/cli_support.h"

namespace turnlab::testing {
namespace {

namespace fs = std::filesystem;

class PeerCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("turnlab_peer_cli_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

constexpr const char* kSmall =
    "seed: 3\nduration_s: 30\nintersection: {approach_length_m: 60}\n"
    "traffic: {flow_rate_vph: 500}\nego: {distance_to_stop_line_m: 20}\n"
    "signal: {enabled: true, cycle_s: 40, green_s: 20, offset_s: 2}\n";

TEST_F(PeerCli, RunFolderIsScoredAndRenderedLikeARun) {
  const fs::path scenario = Write("small.yaml", kSmall);
  const fs::path out = dir_ / "run";
  const Result r = Cli("peer sumo " + scenario.string() + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f :
       {"summary.json", "scenario.yaml", "tracks.csv", "ego.csv", "drivers.csv", "plans.jsonl",
        "scene.json", "sumo/net.net.xml", "sumo/routes.rou.xml", "sumo/fcd.xml", "sumo/ssm.xml"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  const auto summary = nlohmann::json::parse(Slurp(out / "summary.json"));
  EXPECT_EQ(summary["planner"]["name"], "sumo");
  EXPECT_EQ(summary["status"], "completed") << summary["message"];
  EXPECT_TRUE(summary["metrics"].contains("pet_s"));
  const Result score = Cli("score " + out.string() + " --json");
  ASSERT_EQ(score.exit_code, 0) << score.output;
  const auto metrics = nlohmann::json::parse(score.output);
  EXPECT_EQ(metrics["travel_time_s"], summary["ego"]["travel_time_s"]);
  EXPECT_EQ(metrics["crossed"], 1);
  const Result render = Cli("render " + out.string() + " --frames " + (dir_ / "frames").string() +
                            " --size 160x90 --fps 1");
  EXPECT_EQ(render.exit_code, 0) << render.output;
  EXPECT_TRUE(fs::exists(dir_ / "frames" / "frame_000000.png"));
}

TEST_F(PeerCli, StudyRunsSumoBesideAPlannerOnTheSameScenarios) {
  Write("small.yaml", kSmall);
  const fs::path study = Write("study.yaml",
                               "scenario: small.yaml\nplanners: [gap, sumo]\nseed: 4\n"
                               "scenarios: 2\nset: {duration_s: 30}\n");
  const fs::path out = dir_ / "study";
  const Result r = Cli("study " + study.string() + " --jobs 2 --no-figures --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string csv = Slurp(out / "results.csv");
  for (const char* id : {"all-000-gap", "all-000-sumo", "all-001-gap", "all-001-sumo"}) {
    EXPECT_NE(csv.find(std::string("\n") + id + ","), std::string::npos) << id << "\n" << csv;
  }
  EXPECT_EQ(csv.find(",error,"), std::string::npos) << csv;
  EXPECT_NE(Slurp(out / "table.md").find("sumo"), std::string::npos);
  EXPECT_FALSE(fs::exists(out / "runs" / "all-000-sumo.sumo"));  // SUMO's files removed
}

TEST_F(PeerCli, MissingSumoExitsTwoSayingWhatToInstall) {
  const fs::path scenario = Write("small.yaml", kSmall);
  const Result r = Cli("peer sumo " + scenario.string() + " --sumo " + (dir_ / "nosumo").string() +
                       " --out " + (dir_ / "run").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--sumo"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("install Debian's package sumo"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "run" / "summary.json"));
}

TEST_F(PeerCli, UnexportableScenarioExitsTwoNamingTheField) {
  const fs::path scenario = Write("inside.yaml",
                                  "seed: 1\ntraffic:\n  flow_rate_vph: 0\n  vehicles:\n    - "
                                  "{lane: 0, distance_to_stop_line_m: "
                                  "-4, speed_mps: 10}\n");
  const Result r = Cli("peer sumo " + scenario.string() + " --out " + (dir_ / "run").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("inside.yaml"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("traffic.vehicles[0].distance_to_stop_line_m"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "run"));
}

}  // namespace
}  // namespace turnlab::testing
