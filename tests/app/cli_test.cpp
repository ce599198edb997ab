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
#include <regex>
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
  for (const char* sub : {"", "run", "validate", "demo", "free-flow", "scenario-reference"}) {
    const Result r = Cli(std::string(sub) + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub << ": " << r.output;
    EXPECT_NE(r.output.find("Usage"), std::string::npos) << sub;
  }
}

TEST_F(CliTest, FreeFlowPrintsTheLeastTimeAndEachPlannersRatio) {
  const Result r = Cli("free-flow embedded:default");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // 60.5 m from 8 m/s under v <= 15, a_lat <= 3, a in [-3, 2]: 7.54 s
  EXPECT_NE(r.output.find("least time 7.54 s"), std::string::npos) << r.output;
  for (const char* planner : {"icmp ", "pf ", "gap "}) {
    EXPECT_NE(r.output.find(std::string("  ") + planner), std::string::npos) << r.output;
  }
  EXPECT_NE(r.output.find("x the least time"), std::string::npos) << r.output;
  EXPECT_EQ(Cli("free-flow /nonexistent.yaml").exit_code, 2);
}

TEST_F(CliTest, OnTheEmptyRoadTheIcmpIsTheFastestAndWithin15PercentOfTheLeastTime) {
  const Result r = Cli("free-flow embedded:default");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto time_of = [&](const std::string& planner) {
    const std::smatch m = [&] {
      std::smatch found;
      std::regex_search(r.output, found, std::regex("  " + planner + " +([0-9.]+) s, ([0-9.]+) x"));
      return found;
    }();
    EXPECT_EQ(m.size(), 3u) << planner << " in " << r.output;
    return m.size() == 3 ? std::pair{std::stod(m[1]), std::stod(m[2])} : std::pair{0.0, 0.0};
  };
  const auto [icmp, icmp_ratio] = time_of("icmp");
  EXPECT_LE(icmp_ratio, 1.15) << r.output;
  EXPECT_LT(icmp, time_of("pf").first) << r.output;
  EXPECT_LT(icmp, time_of("gap").first) << r.output;
}

TEST_F(CliTest, ShippedScenariosValidate) {
  for (const char* name : {"default", "low_flow", "dense_platoon", "gl_like"}) {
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

TEST_F(CliTest, BinaryCopiedAloneRunsTheEmbeddedDefaultWithTheSameLogs) {
  // the copy finds no assets/ or scripts/ beside it: models and scenarios are compiled in
  const fs::path alone = dir_ / "alone";
  fs::create_directories(alone);
  fs::copy_file(TURNLAB_CLI, alone / "turnlab");
  const Result a =
      Shell("cd " + alone.string() + " && ./turnlab run embedded:default --planner icmp --out out");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const std::string scenario = std::string(TURNLAB_SOURCE_DIR) + "/assets/scenarios/default.yaml";
  const Result b = Cli("run " + scenario + " --planner icmp --out " + (dir_ / "b").string());
  ASSERT_EQ(b.exit_code, 0) << b.output;
  for (const char* f : {"tracks.csv", "ego.csv", "drivers.csv"}) {  // plans.jsonl holds wall times
    EXPECT_EQ(Slurp(alone / "out" / f), Slurp(dir_ / "b" / f)) << f;
  }
  const Result bad = Cli("run embedded:nope");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("embedded:default"), std::string::npos) << bad.output;
}

TEST_F(CliTest, ScenarioNamesItsOwnConflictPointModels) {
  // planner.icmp.models: the shipped models copied into a folder give the shipped results
  const std::string src = TURNLAB_SOURCE_DIR;
  fs::create_directories(dir_ / "models");
  for (const char* m : {"leading.yaml", "following.yaml"}) {
    fs::copy_file(src + "/assets/models/" + m, dir_ / "models" / m);
  }
  std::string text = Slurp(src + "/assets/scenarios/default.yaml");
  const std::string planner = "planner:\n";
  ASSERT_NE(text.find(planner), std::string::npos);
  text.insert(text.find(planner) + planner.size(), "  icmp:\n    models: models\n");
  const fs::path own = Write("own.yaml", text);
  const Result a = Cli("run " + own.string() + " --out " + (dir_ / "a").string());
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const Result b =
      Cli("run " + src + "/assets/scenarios/default.yaml --out " + (dir_ / "b").string());
  ASSERT_EQ(b.exit_code, 0) << b.output;
  EXPECT_EQ(Slurp(dir_ / "a" / "tracks.csv"), Slurp(dir_ / "b" / "tracks.csv"));
  // a broken model is bad input naming the key and the file's line
  std::ofstream(dir_ / "models" / "following.yaml", std::ios::trunc)
      << "type: gaussian_mixture\nversion: 1\ncomponents: []\n";
  for (const std::string& command :
       {"validate " + own.string(), "run " + own.string() + " --out " + (dir_ / "c").string()}) {
    const Result r = Cli(command);
    EXPECT_EQ(r.exit_code, 2) << command << r.output;
    EXPECT_NE(r.output.find("planner.icmp.models: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("following.yaml:3: components"), std::string::npos) << r.output;
  }
}

TEST_F(CliTest, CommandsThatDoNotRenderNeverLoadOsmesa) {
  // LD_DEBUG=libs prints every library the loader maps; libOSMesa (and LLVM) only on rendering
  const std::string scenario = std::string(TURNLAB_SOURCE_DIR) + "/assets/scenarios/default.yaml";
  const Result v = Shell("LD_DEBUG=libs " + std::string(TURNLAB_CLI) + " validate " + scenario);
  ASSERT_EQ(v.exit_code, 0) << v.output;
  EXPECT_EQ(v.output.find("libOSMesa"), std::string::npos);
  EXPECT_EQ(v.output.find("libLLVM"), std::string::npos);
  const Result r = Shell("LD_DEBUG=libs " + std::string(TURNLAB_CLI) + " run " + scenario +
                         " --duration 2 --out " + (dir_ / "r").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("libOSMesa"), std::string::npos);
  // and a render does load it, on first use
  const Result f =
      Shell("LD_DEBUG=libs " + std::string(TURNLAB_CLI) + " render " + (dir_ / "r").string() +
            " --frames " + (dir_ / "frames").string() + " --size 64x48 --fps 2");
  ASSERT_EQ(f.exit_code, 0) << f.output.substr(f.output.size() > 2000 ? f.output.size() - 2000 : 0);
  EXPECT_NE(f.output.find("libOSMesa"), std::string::npos);
}

TEST_F(CliTest, RunHelpListsThePlanners) {
  const Result r = Cli("run --help");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("icmp, pf, gap"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("embedded:default"), std::string::npos) << r.output;
}

TEST_F(CliTest, DemoRunsTheEmbeddedScenarioAndSaysWhereItWrote) {
  const Result r = Cli("demo --out " + (dir_ / "demo").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "demo" / "summary.json"));
  EXPECT_NE(r.output.find((dir_ / "demo").string()), std::string::npos) << r.output;
}

}  // namespace
