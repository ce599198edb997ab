// turnlab run / study --planner-lib, run as a user would: the example plug-in drives a run and a
// study as the planner "plugin", its run folder scores; bad libraries and flags exit 2.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/app/cli_support.h"

namespace {

namespace fs = std::filesystem;
using turnlab::testing::Cli;
using turnlab::testing::Result;
using turnlab::testing::Slurp;

std::string Plugin(const std::string& name) {
  return std::string(TURNLAB_TEST_PLUGINS) + "/" + name + ".so";
}

class PluginCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("turnlab_plugin_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(PluginCli, RunWithThePluginCompletesTheTurnAndItsFolderScores) {
  const fs::path out = dir_ / "run";
  const Result r = Cli("run embedded:default --planner-lib " + Plugin("window_planner") +
                       " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("with planner window"), std::string::npos) << r.output;
  const auto summary = nlohmann::json::parse(Slurp(out / "summary.json"));
  EXPECT_EQ(summary["planner"]["name"], "window");
  EXPECT_EQ(summary["status"], "completed");
  const Result score = Cli("score " + out.string());
  EXPECT_EQ(score.exit_code, 0) << score.output;
}

TEST_F(PluginCli, BadLibrariesAndFlagsExitTwoNamingTheFault) {
  const struct {
    std::string args, message;
  } cases[] = {
      {"--planner-lib " + Plugin("missing"), Plugin("missing") + ": no such planner plug-in file"},
      {"--planner-lib " + Plugin("other_abi_plugin"), "built for plug-in ABI 2"},
      {"--planner-lib " + Plugin("window_planner") + " --planner gap",
       "the plug-in runs as the planner plugin"},
      {"--planner plugin", "no planner plug-in is loaded; pass --planner-lib"},
  };
  for (const auto& c : cases) {
    const Result r = Cli("run embedded:default --out " + (dir_ / "o").string() + " " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << ": " << r.output;
  }
  EXPECT_FALSE(fs::exists(dir_ / "o"));
}

TEST_F(PluginCli, StudyRunsThePluginAsThePlannerPlugin) {
  std::ofstream(dir_ / "s.yaml") << "name: s\nscenario: low_flow\nplanners: [gap, plugin]\n"
                                    "seed: 3\nscenarios: 2\nset: {duration_s: 25}\n";
  const std::string study =
      "study " + (dir_ / "s.yaml").string() + " --out " + (dir_ / "s").string() + " --no-figures";
  const Result missing = Cli(study);
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("planners lists plugin: pass --planner-lib"), std::string::npos)
      << missing.output;
  const Result r = Cli(study + " --jobs 2 --planner-lib " + Plugin("window_planner"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string results = Slurp(dir_ / "s" / "results.csv");
  EXPECT_NE(results.find(",plugin,"), std::string::npos) << results;
  EXPECT_EQ(results.find(",error,"), std::string::npos) << results;
}

}  // namespace
