// The turnlab command line, run as a user would: exit codes, messages, outputs.
#include <gtest/gtest.h>
#include <unistd.h>

#include "tests/app/cli_support.h"

#include <sys/wait.h>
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

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("turnlab_cli_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(getpid()));  // a folder of its own, also beside another test run
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  fs::path dir_;
};

TEST_F(CliTest, HelpOnEverySubcommandExitsZero) {
  for (const char* sub : {"", "run", "validate", "demo", "scenario-reference"}) {
    const Result r = Cli(std::string(sub) + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub << ": " << r.output;
    EXPECT_NE(r.output.find("Usage"), std::string::npos) << sub;
  }
}

TEST_F(CliTest, ShippedScenariosValidate) {
  for (const char* name : {"default", "low_flow", "dense_platoon"}) {
    const Result r =
        Cli("validate " + std::string(TURNLAB_SOURCE_DIR) + "/assets/scenarios/" + name + ".yaml");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("valid scenario"), std::string::npos);
  }
}

TEST_F(CliTest, BadScenarioFilesExitTwoNamingFileLineAndField) {
  struct Case {
    std::string name, text, field;
    int line;
  };
  const std::vector<Case> cases = {
      {"unknown_key.yaml", "seed: 1\ntraffic:\n  flow_rate: 900\n", "traffic.flow_rate", 3},
      {"wrong_type.yaml", "seed: 1\nduration_s: long\n", "duration_s", 2},
      {"negative_width.yaml", "intersection:\n  lane_width_m: -3.5\n", "intersection.lane_width_m",
       2},
      {"nan.yaml", "traffic:\n  idm:\n    time_headway_s: .nan\n", "traffic.idm.time_headway_s", 3},
  };
  for (const Case& c : cases) {
    const fs::path p = Write(c.name, c.text);
    for (const char* sub : {"validate", "run"}) {
      const std::string out = std::string(sub) == "run" ? " --out " + (dir_ / "o").string() : "";
      const Result r = Cli(std::string(sub) + " " + p.string() + out);
      EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.output;
      EXPECT_NE(r.output.find(c.name + ":" + std::to_string(c.line)), std::string::npos)
          << c.name << ": " << r.output;
      EXPECT_NE(r.output.find(c.field), std::string::npos) << c.name << ": " << r.output;
      EXPECT_NE(r.output.find("expected"), std::string::npos) << r.output;
    }
  }
  EXPECT_FALSE(fs::exists(dir_ / "o"));  // nothing ran
}

TEST_F(CliTest, MissingFileExitsTwoNamingThePath) {
  const Result r = Cli("validate " + (dir_ / "nope.yaml").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("nope.yaml"), std::string::npos) << r.output;
}

TEST_F(CliTest, BadFlagsExitTwo) {
  const std::string scenario = std::string(TURNLAB_SOURCE_DIR) + "/assets/scenarios/default.yaml";
  for (const std::string flags :
       {"--seed -1", "--seed abc", "--planner teleport", "--frobnicate", "--duration 0"}) {
    const Result r = Cli("run " + scenario + " " + flags + " --out " + (dir_ / "o").string());
    EXPECT_EQ(r.exit_code, 2) << flags << ": " << r.output;
  }
  const Result r = Cli("run " + scenario + " --planner teleport");
  EXPECT_NE(r.output.find("teleport"), std::string::npos) << r.output;
  EXPECT_EQ(Cli("").exit_code, 2);  // a subcommand is required
}

TEST_F(CliTest, RunWritesOutputsAndSameSeedGivesIdenticalTracks) {
  const std::string scenario = std::string(TURNLAB_SOURCE_DIR) + "/assets/scenarios/default.yaml";
  const Result a = Cli("run " + scenario + " --seed 5 --out " + (dir_ / "a").string());
  const Result b = Cli("run " + scenario + " --seed 5 --out " + (dir_ / "b").string());
  ASSERT_EQ(a.exit_code, 0) << a.output;
  ASSERT_EQ(b.exit_code, 0) << b.output;
  for (const char* f : {"summary.json", "tracks.csv", "ego.csv", "drivers.csv", "plans.jsonl"}) {
    EXPECT_TRUE(fs::exists(dir_ / "a" / f)) << f;
  }
  EXPECT_EQ(Slurp(dir_ / "a" / "tracks.csv"), Slurp(dir_ / "b" / "tracks.csv"));
  const auto summary = nlohmann::json::parse(Slurp(dir_ / "a" / "summary.json"));
  EXPECT_EQ(summary["scenario"], "default");
  EXPECT_EQ(summary["seed"], 5);
  EXPECT_EQ(summary["planner"]["name"], "icmp");
  EXPECT_TRUE(summary["status"] == "completed" || summary["status"] == "timeout");
  EXPECT_TRUE(summary.contains("duration_s"));
  EXPECT_TRUE(summary["ego"].contains("travel_time_s"));
  EXPECT_TRUE(summary["ego"].contains("crossed"));
  EXPECT_TRUE(summary["collisions"].is_array());
  const std::string tracks = Slurp(dir_ / "a" / "tracks.csv");
  EXPECT_EQ(tracks.substr(0, tracks.find('\n')),
            "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width");
}

TEST_F(CliTest, DemoRunsTheEmbeddedScenarioAndSaysWhereItWrote) {
  const Result r = Cli("demo --out " + (dir_ / "demo").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "demo" / "summary.json"));
  EXPECT_NE(r.output.find((dir_ / "demo").string()), std::string::npos) << r.output;
}

}  // namespace
