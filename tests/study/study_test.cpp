// Study files and their expansion into runs (study/study.h), and the study tables.
#include "study/study.h"

#include <gtest/gtest.h>

#include <filesystem>

#include <cmath>
#include <set>
#include <string>

#include "sim/scenario_loader.h"
#include "sim/simulation.h"
#include "study/study_report.h"

namespace turnlab::study {
namespace {

using namespace turnlab::sim;  // the run loop and its log, under test here

StudySpec Load(const std::string& yaml) { return LoadStudyText(yaml, "s.yaml", "."); }

// The first diagnostic of loading `yaml` (fails the test when it loads).
ScenarioDiagnostic Problem(const std::string& yaml) {
  try {
    const StudySpec spec = Load(yaml);
    ExpandStudy(spec);
  } catch (const ScenarioError& e) {
    return e.diagnostics().front();
  }
  ADD_FAILURE() << "loaded without error:\n" << yaml;
  return {};
}

const char* kTwoCells = R"(name: t
scenario: default
planners: [icmp, gap]
seed: 5
scenarios: 4
set: {duration_s: 40}
cells:
  - name: low
    draw: {traffic.flow_rate_vph: [300, 800]}
  - name: high
    draw: {traffic.flow_rate_vph: [1201, 1600]}
)";

TEST(StudyFile, EveryScenarioRunsWithEveryPlannerOnTheSameSeedAndDraws) {
  const StudySpec spec = Load(kTwoCells);
  const auto runs = ExpandStudy(spec);
  ASSERT_EQ(runs.size(), 2u * 4u * 2u);
  std::set<std::string> ids;
  std::set<int> seeds;
  for (std::size_t i = 0; i < runs.size(); i += 2) {
    const StudyRun& a = runs[i];
    const StudyRun& b = runs[i + 1];
    EXPECT_EQ(a.planner, "icmp");
    EXPECT_EQ(b.planner, "gap");
    EXPECT_EQ(a.resolved.planner.name, "icmp");
    EXPECT_EQ(b.resolved.planner.name, "gap");
    EXPECT_EQ(a.resolved.seed, b.resolved.seed);
    EXPECT_EQ(a.resolved.traffic.flow_rate_vph, b.resolved.traffic.flow_rate_vph);
    EXPECT_EQ(a.resolved.duration_s, 40.0);
    const double flow = a.resolved.traffic.flow_rate_vph;
    if (a.cell == "low") {
      EXPECT_GE(flow, 300.0);
      EXPECT_LT(flow, 800.0);
      EXPECT_EQ(FlowGroup(flow), "low");
    } else {
      EXPECT_GE(flow, 1201.0);
      EXPECT_LT(flow, 1600.0);
      EXPECT_EQ(FlowGroup(flow), "high");
    }
    seeds.insert(a.resolved.seed);
    ids.insert(a.id);
    ids.insert(b.id);
  }
  EXPECT_EQ(seeds.size(), 8u) << "every scenario has its own seed";
  EXPECT_EQ(ids.size(), runs.size()) << "run ids are unique";
  EXPECT_EQ(runs.front().id, "low-000-icmp");
}

TEST(StudyFile, SumoIsARowOnTheSameScenariosKeepingTheScenariosPlanner) {
  const auto runs = ExpandStudy(Load("scenario: default\nplanners: [pf, sumo]\nscenarios: 2\n"));
  ASSERT_EQ(runs.size(), 4u);
  for (std::size_t i = 0; i < runs.size(); i += 2) {
    EXPECT_EQ(runs[i + 1].planner, "sumo");
    EXPECT_EQ(runs[i + 1].id, runs[i].id.substr(0, runs[i].id.size() - 2) + "sumo");
    EXPECT_EQ(runs[i + 1].resolved.seed, runs[i].resolved.seed);
    // SUMO drives its own ego: the scenario's planner name stays a valid one
    EXPECT_EQ(runs[i + 1].resolved.planner.name, "icmp");
  }
  EXPECT_TRUE(IsPeer("sumo"));
  EXPECT_FALSE(IsPeer("gap"));
}

TEST(StudyFile, ExpansionIsReproducibleAndFollowsTheStudySeed) {
  const auto a = ExpandStudy(Load(kTwoCells));
  const auto b = ExpandStudy(Load(kTwoCells));
  std::string other = kTwoCells;
  other.replace(other.find("seed: 5"), 7, "seed: 6");
  const auto c = ExpandStudy(Load(other));
  ASSERT_EQ(a.size(), c.size());
  int same_seed = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].resolved.seed, b[i].resolved.seed);
    EXPECT_EQ(a[i].resolved.traffic.flow_rate_vph, b[i].resolved.traffic.flow_rate_vph);
    same_seed += a[i].resolved.seed == c[i].resolved.seed;
  }
  EXPECT_EQ(same_seed, 0);
}

TEST(StudyFile, SweepRepeatsEveryScenarioPerPointWithItsColumn) {
  const StudySpec spec = Load(R"(scenario: default
planners: [gap]
scenarios: 2
sweep:
  traffic.driver.noncompliant_share: [0.0, 0.2, 0.4]
  ego.vehicle.mass_kg: [1300, 1600]
)");
  const auto runs = ExpandStudy(spec);
  ASSERT_EQ(runs.size(), 2u * 6u);
  EXPECT_EQ(runs[0].swept[0].first, "noncompliant_share");
  EXPECT_EQ(runs[0].swept[1].first, "mass_kg");
  EXPECT_EQ(runs[0].id, "all-p0-000-gap");
  // the last axis moves fastest; every point keeps the scenario's seed
  EXPECT_EQ(runs[1].resolved.ego.vehicle.mass_kg, 1600.0);
  EXPECT_EQ(runs[2].resolved.traffic.driver.noncompliant_share, 0.2);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(runs[i].resolved.seed, runs[0].resolved.seed);
  EXPECT_NE(runs[6].resolved.seed, runs[0].resolved.seed);
}

TEST(StudyFile, ShardsAreDisjointAndCoverTheStudy) {
  const auto runs = ExpandStudy(Load(kTwoCells));
  std::multiset<std::string> seen;
  for (int i = 1; i <= 3; ++i) {
    for (const auto& r : ShardOf(runs, i, 3)) seen.insert(r.id);
  }
  ASSERT_EQ(seen.size(), runs.size());
  for (const auto& r : runs) EXPECT_EQ(seen.count(r.id), 1u) << r.id;
  EXPECT_THROW(ShardOf(runs, 0, 3), std::invalid_argument);
  EXPECT_THROW(ShardOf(runs, 4, 3), std::invalid_argument);
}

TEST(StudyFile, BadStudiesNameTheLineAndField) {
  struct Case {
    std::string yaml, field, words;
    int line;
  };
  const Case cases[] = {
      {"scenario: default\nplanners: [icmp]\nscenarioz: 3\n", "scenarioz", "unknown key", 3},
      {"scenario: default\nplanners: [icmp, warp]\n", "planners[1]", "unknown planner warp", 2},
      {"scenario: default\nplanners: [icmp]\nscenarios: -1\n", "scenarios", "integer", 3},
      {"scenario: nowhere.yaml\nplanners: [icmp]\n", "scenario", "cannot load", 1},
      {"planners: [icmp]\n", "scenario", "missing", 0},
      {"scenario: default\nplanners: [gap]\nset:\n  traffic.flow_rate_vph: 9000\n",
       "traffic.flow_rate_vph", "expected a number in [0, 3600]", 4},
      {"scenario: default\nplanners: [gap]\nset:\n  traffic.flow_rat: 900\n", "traffic.flow_rat",
       "unknown", 4},
      {"scenario: default\nplanners: [gap]\ncells:\n  - name: a\n    draw: {duration_s: [9, "
       "1]}\n",
       "cells[0].draw.duration_s", "lo <= hi", 5},
      {"scenario: default\nplanners: [gap]\ncase: {cell: all, planner: icmp}\n", "case.planner",
       "study's planners", 3},
      {"scenario: default\nplanners: [gap]\nsweep:\n  ego.speed_mps: []\n", "sweep.ego.speed_mps",
       "non-empty", 4},
      {"scenario: [default\n", "", "invalid YAML", 2},  // where the parser gives up
  };
  for (const Case& c : cases) {
    const ScenarioDiagnostic d = Problem(c.yaml);
    EXPECT_EQ(d.file, "s.yaml") << c.yaml;
    EXPECT_EQ(d.field, c.field) << c.yaml;
    EXPECT_EQ(d.line, c.line) << c.yaml;
    EXPECT_NE(d.message.find(c.words), std::string::npos) << c.yaml << "\n" << d.message;
  }
}

TEST(StudyRecords, RecordJsonRoundTripsAndTablesSortById) {
  RunRecord a;
  a.id = "low-001-icmp";
  a.row = {{"run_id", a.id}, {"planner", "icmp"}, {"flow_group", "low"}, {"pet_s", "2.5"}};
  a.timing = {{"planner_median_ms", 0.8}};
  a.jerk = {{0.0, 0.25}, {0.1, -0.5}};
  a.cycles = {{3, 0.7, 2}};
  const RunRecord b = ParseRecordJson(RecordJson(a), "x.json");
  EXPECT_EQ(b.id, a.id);
  EXPECT_EQ(b.row, a.row);
  EXPECT_EQ(b.timing, a.timing);
  EXPECT_EQ(b.jerk, a.jerk);
  EXPECT_EQ(b.cycles, a.cycles);
  RunRecord c = a;
  c.id = "low-000-icmp";
  c.row[0].second = c.id;
  const std::string csv = ResultsCsv({a, c});
  EXPECT_EQ(csv,
            "run_id,planner,flow_group,pet_s\nlow-000-icmp,icmp,low,2.5\n"
            "low-001-icmp,icmp,low,2.5\n");
  EXPECT_EQ(SamplesCsv({a}),
            "run_id,planner,flow_group,kind,x,y\n"
            "low-001-icmp,icmp,low,jerk,0,0.25\nlow-001-icmp,icmp,low,jerk,0.1,-0.5\n");
  EXPECT_THROW(ParseRecordJson("{\"id\": 3}", "bad.json"), std::runtime_error);
}

// A record with the columns the tables read.
RunRecord Row(const std::string& scenario, const std::string& planner, double pet, double travel,
              int tp, int fp, int tn, int fn) {
  RunRecord r;
  r.id = scenario + "-" + planner;
  r.row = {{"run_id", r.id},
           {"planner", planner},
           {"flow_group", "medium"},
           {"status", "completed"},
           {"collision", "0"},
           {"pet_s", std::to_string(pet)},
           {"travel_time_s", std::to_string(travel)},
           {"pred_tp", std::to_string(tp)},
           {"pred_fp", std::to_string(fp)},
           {"pred_tn", std::to_string(tn)},
           {"pred_fn", std::to_string(fn)}};
  return r;
}

TEST(StudyTables, Table1CountsAndTable2PValuesComeFromTheRecords) {
  StudySpec spec = Load("scenario: default\nplanners: [icmp, gap]\nscenarios: 3\n");
  std::vector<RunRecord> records = {
      Row("all-000", "icmp", 2.0, 10.0, 3, 1, 5, 0), Row("all-000", "gap", 4.0, 12.0, 0, 0, 0, 0),
      Row("all-001", "icmp", 2.5, 11.0, 1, 0, 4, 1), Row("all-001", "gap", 4.6, 13.0, 0, 0, 0, 0),
      Row("all-002", "icmp", 3.0, 12.5, 0, 0, 2, 0), Row("all-002", "gap", 5.3, 14.0, 0, 0, 0, 0),
  };
  const std::string md = StudyTables(spec, records);
  // Table 1 of icmp: TP 4, FP 1, TN 11, FN 1 -> accuracy 15/17, recall 4/5
  EXPECT_NE(md.find("| preempt | 4 (TP) | 1 (FP) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| yield | 1 (FN) | 11 (TN) |"), std::string::npos) << md;
  EXPECT_NE(md.find("N = 17, accuracy 88.24 %, recall 80.00 %"), std::string::npos) << md;
  // Table 2: PET mean (SD) 2.50 (0.50) vs 4.63 (0.65); exact rank-sum of 3 vs 3 fully separated
  // samples: p = 2 / C(6, 3) = 0.1; signed rank of 3 distinct negative differences (-2.0, -2.1,
  // -2.3): V = 0, p = 2 / 2^3 = 0.25
  EXPECT_NE(md.find("| PET [s] | 2.50 (0.50) | 4.63 (0.65) | 0.100 / 0.250 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("6 runs."), std::string::npos) << md;
}

TEST(StudyTables, SignalTableSharesTurnsByPhasePerFlowAndPlanner) {
  StudySpec spec = Load("scenario: default\nplanners: [icmp, gap]\nscenarios: 4\n");
  std::vector<RunRecord> records;
  const char* phases[] = {"green", "yellow", "red", "none"};
  for (int k = 0; k < 4; ++k) {
    for (const char* p : {"icmp", "gap"}) {
      RunRecord r = Row("all-00" + std::to_string(k), p, 2.0, 10.0, 0, 0, 0, 0);
      r.row.emplace_back("flow_rate_vph", "600");
      r.row.emplace_back("signal", "0");
      r.row.emplace_back("turn_phase", std::string(p) == "icmp" ? phases[k] : "yellow");
      r.row.emplace_back("travel_time_far_s", std::to_string(40.0 + k));
      records.push_back(r);
    }
  }
  EXPECT_EQ(StudyTables(spec, records).find("## Signal"), std::string::npos);
  for (auto& r : records) {
    for (auto& [k, v] : r.row) {
      if (k == "signal") v = "1";
    }
  }
  const std::string md = StudyTables(spec, records);
  // icmp: 3 turns (one run never entered), a third in each phase; far time 41.5 (1.29)
  EXPECT_NE(md.find("| 600 | icmp | 4 | 3 | 33 | 33 | 33 | 41.50 (1.29) | 2.00 (0.00) | 0 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| 600 | gap | 4 | 4 | 0 | 100 | 0 |"), std::string::npos) << md;
}

TEST(StudyFile, ANameThatWouldWriteOutsideTheOutFolderIsRejected) {
  for (const char* name : {"../../x", "/tmp/x", ".."}) {
    try {
      Load(std::string("name: \"") + name + "\"\nscenario: default\nplanners: [gap]\n");
      ADD_FAILURE() << "no error for name " << name;
    } catch (const sim::ScenarioError& e) {
      EXPECT_EQ(e.field(), "name") << e.what();
      EXPECT_EQ(e.line(), 1) << e.what();
    }
  }
}

TEST(StudyFile, ASecondDocumentOrALoneCommaIsRejected) {
  for (const char* text : {"scenario: default\nplanners: [gap]\n---\nseed: 3\n", ","}) {
    EXPECT_THROW(Load(text), sim::ScenarioError) << text;
  }
  try {
    Load("scenario: default\nplanners: [gap]\n---\nseed: 3\n");
  } catch (const sim::ScenarioError& e) {
    EXPECT_EQ(e.line(), 4) << e.what();
    EXPECT_NE(std::string(e.what()).find("a second one"), std::string::npos) << e.what();
  }
}

TEST(StudyFile, DuplicateKeysAreRejectedAsInScenarios) {
  const ScenarioDiagnostic top = Problem("scenario: default\nplanners: [gap]\nseed: 1\nseed: 2\n");
  EXPECT_EQ(top.line, 4);
  EXPECT_EQ(top.field, "seed");
  EXPECT_EQ(top.message, "duplicate key (first given on line 3)");
  const ScenarioDiagnostic in_set =
      Problem("scenario: default\nplanners: [gap]\nset:\n  duration_s: 20\n  duration_s: 30\n");
  EXPECT_EQ(in_set.line, 5);
  EXPECT_EQ(in_set.field, "set.duration_s");
  const ScenarioDiagnostic in_cell =
      Problem("scenario: default\nplanners: [gap]\ncells:\n  - name: a\n    name: b\n");
  EXPECT_EQ(in_cell.line, 5);
  EXPECT_EQ(in_cell.field, "cells[0].name");
}

TEST(StudyFile, AComplexKeyInSweepOrSetIsAnInputErrorWithItsLine) {
  const ScenarioDiagnostic sweep =
      Problem("scenario: default\nplanners: [gap]\nsweep:\n  ? {a: 1}\n  : [1, 2]\n");
  EXPECT_EQ(sweep.file, "s.yaml");
  EXPECT_EQ(sweep.line, 4);
  EXPECT_EQ(sweep.field, "sweep.?");
  EXPECT_EQ(sweep.message, "expected a plain key, got a map");
  const ScenarioDiagnostic set =
      Problem("scenario: default\nplanners: [gap]\nset:\n  ? [x, y]\n  : 3\n");
  EXPECT_EQ(set.line, 4);
  EXPECT_EQ(set.message, "expected a plain key, got a sequence");
  const ScenarioDiagnostic draw =
      Problem("scenario: default\nplanners: [gap]\ndraw: {[x]: [1, 2]}\n");
  EXPECT_EQ(draw.line, 3);
  EXPECT_EQ(draw.field, "draw.?");
}

TEST(StudyFile, ASweepThatWouldExpandIntoTooManyRunsIsRefusedBeforeExpanding) {
  // 8 axes of 10 values: 10^8 points, which used to hang in the expansion
  std::string yaml = "scenario: default\nplanners: [gap]\nsweep:\n";
  for (int a = 0; a < 8; ++a) {
    yaml += "  traffic.lane_width_" + std::to_string(a) + ": [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]\n";
  }
  const ScenarioDiagnostic d = Problem(yaml);
  EXPECT_EQ(d.line, 4);  // the sweep's first axis
  EXPECT_NE(d.message.find("expands into 1e+08 runs"), std::string::npos) << d.message;
  EXPECT_NE(d.message.find("at most 100000"), std::string::npos) << d.message;
}

TEST(StudyFile, LongCellNamesAreRefusedSoRunIdsCannotCollide) {
  const std::string a(65, 'a');
  try {
    Load("scenario: default\nplanners: [gap]\ncells:\n  - name: " + a + "\n");
    ADD_FAILURE() << "no error for a 65-character cell name";
  } catch (const sim::ScenarioError& e) {
    EXPECT_EQ(e.field(), "cells[0].name") << e.what();
    EXPECT_NE(std::string(e.what()).find("1 to 64"), std::string::npos) << e.what();
  }
  // two 64-character names that differ in their last character give distinct run ids
  const std::string x(63, 'x');
  const StudySpec spec =
      Load("scenario: default\nplanners: [gap]\nscenarios: 2\ncells:\n  - name: " + x +
           "1\n  - name: " + x + "2\n");
  std::set<std::string> ids;
  for (const StudyRun& r : ExpandStudy(spec)) ids.insert(r.id);
  EXPECT_EQ(ids.size(), 4u);
}

TEST(ShippedStudies, EveryStudyFileLoadsAndExpands) {
  int files = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(TURNLAB_SOURCE_DIR) + "/assets/studies")) {
    if (e.path().extension() != ".yaml") continue;
    ++files;
    const StudySpec spec = LoadStudyFile(e.path());
    EXPECT_FALSE(ExpandStudy(spec).empty()) << e.path();
  }
  EXPECT_GE(files, 4);
}

}  // namespace
}  // namespace turnlab::study
