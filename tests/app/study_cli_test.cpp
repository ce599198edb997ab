// turnlab study / study merge, run as a user would: reproducible results, shards that merge into
// the unsharded study, resumption, bad input.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <sys/wait.h>
#include "tests/app/cli_support.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using turnlab::testing::Cli;
using turnlab::testing::Result;
using turnlab::testing::Shell;
using turnlab::testing::Slurp;

// Two small cells, two planners, short runs: 8 runs of a few simulated seconds each.
const char* kStudy = R"(name: small
scenario: low_flow
planners: [gap, icmp]
seed: 11
scenarios: 2
set: {duration_s: 25}
cells:
  - name: low
    draw: {traffic.flow_rate_vph: [300, 600]}
  - name: medium
    set: {traffic.flow_rate_vph: 1000}
case: {cell: low, scenario: 1, planner: icmp}
)";

class StudyCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("turnlab_study_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(getpid()));  // a folder of its own, also beside another test run
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "small.yaml") << kStudy;
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Study(const std::string& out, const std::string& extra = "") {
    return "study " + (dir_ / "small.yaml").string() + " --out " + (dir_ / out).string() +
           " --jobs 2 --no-figures " + extra;
  }
  fs::path dir_;
};

TEST_F(StudyCli, SameStudyTwiceGivesTheSameResultsAndShardsMergeIntoIt) {
  const Result a = Cli(Study("a"));
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const std::string results = Slurp(dir_ / "a" / "results.csv");
  // 8 runs plus the header, every one finished
  EXPECT_EQ(std::count(results.begin(), results.end(), '\n'), 9) << results;
  EXPECT_EQ(results.find(",error,"), std::string::npos) << results;
  EXPECT_NE(results.find("run_id,scenario,cell,seed,flow_rate_vph,flow_group,planner,status"),
            std::string::npos);
  for (const char* f : {"table.md", "report.html", "timing.csv", "samples.csv", "cycles.csv",
                        "case/drivers.csv", "case/scene.json", "study.yaml"}) {
    EXPECT_TRUE(fs::exists(dir_ / "a" / f)) << f;
  }

  const Result b = Cli(Study("b"));
  ASSERT_EQ(b.exit_code, 0) << b.output;
  EXPECT_EQ(Slurp(dir_ / "b" / "results.csv"), results);

  ASSERT_EQ(Cli(Study("s1", "--shard 1/2")).exit_code, 0);
  ASSERT_EQ(Cli(Study("s2", "--shard 2/2")).exit_code, 0);
  const std::string s1 = Slurp(dir_ / "s1" / "results.csv");
  EXPECT_LT(std::count(s1.begin(), s1.end(), '\n'), 9) << "a shard holds part of the study";
  const Result m = Cli("study merge " + (dir_ / "s1").string() + " " + (dir_ / "s2").string() +
                       " --out " + (dir_ / "merged").string() + " --no-figures");
  ASSERT_EQ(m.exit_code, 0) << m.output;
  EXPECT_EQ(Slurp(dir_ / "merged" / "results.csv"), results);
  EXPECT_EQ(Slurp(dir_ / "merged" / "table.md"), Slurp(dir_ / "a" / "table.md"));
}

TEST_F(StudyCli, RerunSkipsFinishedRunsAndRedoesMissingOnes) {
  ASSERT_EQ(Cli(Study("r", "--shard 1/2")).exit_code, 0);
  const Result again = Cli(Study("r"));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("4 to run"), std::string::npos) << again.output;
  const Result full = Cli(Study("full"));
  ASSERT_EQ(full.exit_code, 0);
  EXPECT_EQ(Slurp(dir_ / "r" / "results.csv"), Slurp(dir_ / "full" / "results.csv"));
}

// The lines of `text` that hold `needle`.
std::vector<std::string> LinesWith(const std::string& text, const std::string& needle) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.find(needle) != std::string::npos) lines.push_back(line);
  }
  return lines;
}

// A finding of a large study run again alone, with its logs: the same rows as in the whole study.
TEST_F(StudyCli, OnlyRunsTheListedRunsAndScenariosAsTheWholeStudyDoes) {
  ASSERT_EQ(Cli(Study("all")).exit_code, 0);
  const Result r = Cli(Study("only", "--only medium-001,low-000-gap --keep-logs"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string all = Slurp(dir_ / "all" / "results.csv");
  const std::string only = Slurp(dir_ / "only" / "results.csv");
  EXPECT_EQ(std::count(only.begin(), only.end(), '\n'), 4) << only;  // header and 3 runs
  for (const char* id : {"medium-001-gap,", "medium-001-icmp,", "low-000-gap,"}) {
    EXPECT_EQ(LinesWith(only, id), LinesWith(all, id)) << id;
    EXPECT_EQ(LinesWith(only, id).size(), 1u) << id;
  }
  EXPECT_TRUE(fs::exists(dir_ / "only" / "runs" / "medium-001-icmp" / "scenario.yaml"));

  const Result bad = Cli(Study("bad", "--only low-000,medium-007"));
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--only medium-007: no run or scenario"), std::string::npos)
      << bad.output;
}

// The record files of the study folder `dir`, by name.
std::vector<fs::path> Records(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir / "runs")) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST_F(StudyCli, AnErrorRecordIsRetriedOnARerun) {
  ASSERT_EQ(Cli(Study("e", "--shard 1/2")).exit_code, 0);
  const std::string results = Slurp(dir_ / "e" / "results.csv");
  // one run as a killed process leaves it: an error record
  const fs::path victim = Records(dir_ / "e").front();
  std::string text = Slurp(victim);
  const std::size_t at = text.find("\"status\":\"");
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, text.find('"', at + 10) - at + 1, "\"status\":\"error\"");
  std::ofstream(victim) << text;
  ASSERT_NE(Cli(Study("e", "--shard 1/2")).output.find("1 to run"), std::string::npos);
  EXPECT_EQ(Slurp(dir_ / "e" / "results.csv"), results);
  EXPECT_EQ(Slurp(dir_ / "e" / "results.csv").find(",error,"), std::string::npos);
}

TEST_F(StudyCli, ASecondStudyIntoALockedFolderExitsTwo) {
  fs::create_directories(dir_ / "l");
  const int fd = open((dir_ / "l" / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);  // as a running study holds it
  const Result second = Cli(Study("l", "--shard 1/4"));
  EXPECT_EQ(second.exit_code, 2) << second.output;
  EXPECT_NE(second.output.find("is in use by another study"), std::string::npos) << second.output;
  EXPECT_FALSE(fs::exists(dir_ / "l" / "study.yaml"));
  close(fd);
  EXPECT_EQ(Cli(Study("l", "--shard 1/4")).exit_code, 0);
}

TEST_F(StudyCli, AFullDiskLeavesValidRecordsAndARerunCompletesTheStudy) {
  ASSERT_EQ(Cli(Study("clean")).exit_code, 0);
  // files above 8 KiB cannot be written (EFBIG, as ENOSPC on a full disk): the case run's logs
  // and the longer records fail
  const Result full =
      Shell("trap '' XFSZ; ulimit -f 16; " + std::string(TURNLAB_CLI) + " " + Study("d"));
  EXPECT_EQ(full.exit_code, 1) << full.output;
  EXPECT_NE(full.output.find("File too large"), std::string::npos) << full.output;
  const std::vector<fs::path> left = Records(dir_ / "d");
  EXPECT_LT(left.size(), 8u) << "some records could not be written";
  for (const fs::path& p : left) {  // every record there is whole, no temporary file is left
    const std::string text = Slurp(p);
    EXPECT_EQ(p.extension(), ".json") << p;
    EXPECT_TRUE(text.size() > 2 && text.front() == '{' && text.substr(text.size() - 2) == "}\n")
        << p;
  }
  const Result rerun = Cli(Study("d"));
  ASSERT_EQ(rerun.exit_code, 0) << rerun.output;
  EXPECT_EQ(Slurp(dir_ / "d" / "results.csv"), Slurp(dir_ / "clean" / "results.csv"));
  EXPECT_EQ(Slurp(dir_ / "d" / "case" / "tracks.csv"),
            Slurp(dir_ / "clean" / "case" / "tracks.csv"));
}

TEST_F(StudyCli, BadInputExitsTwoWithTheFileAndLine) {
  std::ofstream(dir_ / "bad.yaml") << "scenario: default\nplanners: [icmp, teleport]\n";
  const Result r = Cli("study " + (dir_ / "bad.yaml").string() + " --out " + (dir_ / "x").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:2: planners[1]"), std::string::npos) << r.output;
  EXPECT_EQ(Cli(Study("y", "--shard 3/2")).exit_code, 2);
  // a folder of another study is refused, not overwritten
  ASSERT_EQ(Cli(Study("z", "--shard 1/4")).exit_code, 0);
  std::ofstream(dir_ / "other.yaml") << std::string(kStudy) + "# changed\n";
  const Result other = Cli("study " + (dir_ / "other.yaml").string() + " --out " +
                           (dir_ / "z").string() + " --no-figures");
  EXPECT_EQ(other.exit_code, 2) << other.output;
  EXPECT_NE(other.output.find("different study"), std::string::npos) << other.output;
  const Result merge = Cli("study merge " + (dir_ / "nowhere").string());
  EXPECT_EQ(merge.exit_code, 2) << merge.output;
}

TEST_F(StudyCli, TrackSweepsTheVehicleAndCountsBothDrivabilityVerdicts) {
  std::ofstream(dir_ / "track.yaml") << R"(scenario: low_flow
planners: [gap]
scenarios: 1
set: {duration_s: 25}
sweep:
  ego.vehicle.tyre_friction: [0.15, 1.0]
)";
  const Result r = Cli("track " + (dir_ / "track.yaml").string() + " --out " +
                       (dir_ / "t").string() + " --jobs 2 --no-figures");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string csv = Slurp(dir_ / "t" / "track.csv");
  std::istringstream lines(csv);
  std::string header, row;
  std::getline(lines, header);
  ASSERT_EQ(header.rfind("run_id,cell,seed,flow_rate_vph,planner,tyre_friction,status,", 0), 0u)
      << header;
  // every plan was checked by both models, and the four cells of the agreement count them all
  const auto index = [&](const std::string& name) {
    std::istringstream h(header);
    std::string c;
    for (int i = 0; std::getline(h, c, ','); ++i) {
      if (c == name) return i;
    }
    return -1;
  };
  int rows = 0;
  while (std::getline(lines, row)) {
    std::vector<double> v;
    std::istringstream f(row);
    std::string c;
    while (std::getline(f, c, ',')) v.push_back(std::atof(c.c_str()));
    const double checked = v[index("drivability_checked")];
    EXPECT_GT(checked, 0.0) << row;
    EXPECT_EQ(checked, v[index("drivability_both_pass")] + v[index("drivability_kinematic_only")] +
                           v[index("drivability_bullet_only")] + v[index("drivability_both_fail")])
        << row;
    ++rows;
  }
  EXPECT_EQ(rows, 2);
  const std::string md = Slurp(dir_ / "t" / "track.md");
  EXPECT_NE(md.find("## By ego.vehicle.tyre_friction"), std::string::npos) << md;
  EXPECT_NE(md.find("## Proposed drivability thresholds"), std::string::npos) << md;
}

}  // namespace
