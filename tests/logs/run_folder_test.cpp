#include "logs/run_folder.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/format.h"
#include "eval/metrics.h"
#include "logs/outputs.h"
#include "sim/embedded_scenarios.h"
#include "sim/scenario_loader.h"
#include "sim/simulation.h"

namespace turnlab::logs {
namespace {

using namespace turnlab::sim;  // the run loop and its log, under test here
using turnlab::eval::ComputeMetrics;
using turnlab::eval::RunMetrics;

namespace fs = std::filesystem;

/// Every field of a scenario as exact text, by path.
class FieldCollector {
 public:
  std::map<std::string, std::string> values;

  void operator()(const FieldInfo& f, double& x) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    values[prefix_ + std::string(f.name)] = buf;
  }
  void operator()(const FieldInfo& f, int& x) {
    values[prefix_ + std::string(f.name)] = std::to_string(x);
  }
  void operator()(const FieldInfo& f, bool& x) {
    values[prefix_ + std::string(f.name)] = x ? "true" : "false";
  }
  void operator()(const FieldInfo& f, std::string& x) { values[prefix_ + std::string(f.name)] = x; }
  template <class S>
  void Section(std::string_view name, std::string_view /*doc*/, S& sub) {
    const std::string saved = prefix_;
    prefix_ += std::string(name) + ".";
    sub.VisitFields(*this);
    prefix_ = saved;
  }
  void Add(world::TrafficParams t) {
    for (std::size_t i = 0; i < t.lane_shares.size(); ++i) {
      const std::string key = "lane_shares[" + std::to_string(i) + "]";
      (*this)(FieldInfo{key}, t.lane_shares[i]);
    }
    for (std::size_t i = 0; i < t.vehicles.size(); ++i) {
      prefix_ = "vehicles[" + std::to_string(i) + "].";
      world::ExplicitVehicle v = t.vehicles[i];
      v.VisitFields(*this);
    }
    prefix_.clear();
  }

 private:
  std::string prefix_;
};

std::map<std::string, std::string> Fields(const Scenario& s) {
  Scenario copy = s;
  FieldCollector c;
  copy.VisitFields(c);
  c.Add(copy.traffic);
  return c.values;
}

TEST(SaveScenarioYaml, EveryFieldOfAShippedScenarioRoundTrips) {
  for (const char* name : {"default", "dense_platoon", "low_flow"}) {
    Scenario s = LoadEmbeddedScenario(name);
    // values that need every digit, a string with quotes, lane shares, a drawn trait
    s.name = "name with \"quotes\" and: colon";
    s.intersection.lane_width_m = 3.4999999999999996;
    s.traffic.min_headway_s = 0.1 + 0.2;
    s.traffic.lane_shares = {0.1, 0.2, 0.7};
    const Scenario back = LoadScenarioText(SaveScenarioYaml(s), "scenario.yaml");
    const auto want = Fields(s), got = Fields(back);
    EXPECT_GT(want.size(), 90u);
    EXPECT_EQ(got, want) << name << ":\n" << SaveScenarioYaml(s);
  }
}

TEST(SaveScenarioYaml, DrawnTraitsOfListedVehiclesStayDrawn) {
  Scenario s = LoadEmbeddedScenario("dense_platoon");
  ASSERT_FALSE(s.traffic.vehicles.empty());
  s.traffic.vehicles[0].threshold_h_mps2 = world::ExplicitVehicle::kNaN;
  s.traffic.vehicles[0].noncompliant = -1;
  if (s.traffic.vehicles.size() > 1) s.traffic.vehicles[1].reaction_time_s = 0.75;
  const Scenario back = LoadScenarioText(SaveScenarioYaml(s), "scenario.yaml");
  ASSERT_EQ(back.traffic.vehicles.size(), s.traffic.vehicles.size());
  EXPECT_TRUE(std::isnan(back.traffic.vehicles[0].threshold_h_mps2));
  EXPECT_EQ(back.traffic.vehicles[0].noncompliant, -1);
  if (s.traffic.vehicles.size() > 1) EXPECT_EQ(back.traffic.vehicles[1].reaction_time_s, 0.75);
}

class RunFolderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() /
                        ("turnlab_run_folder_" + std::to_string(getpid())));
    fs::remove_all(*dir_);
    log_ = new RunLog(RunScenario(LoadEmbeddedScenario("default")));
    WriteRunOutputs(*log_, *dir_);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete log_;
  }
  // a copy of the run folder with `file` replaced by `content`
  static fs::path Damaged(const std::string& file, const std::string& content) {
    const fs::path d = *dir_ / "damaged";
    fs::remove_all(d);
    fs::create_directories(d);
    for (const auto& e : fs::directory_iterator(*dir_)) {
      if (e.is_regular_file()) fs::copy_file(e.path(), d / e.path().filename());
    }
    std::ofstream(d / file, std::ios::binary | std::ios::trunc) << content;
    return d;
  }
  static std::string Read(const std::string& file) {
    std::ifstream f(*dir_ / file, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  }
  static std::string ErrorOf(const fs::path& d) {
    try {
      ReadRunFolder(d);
    } catch (const RunFolderError& e) {
      return e.what();
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "";
  }
  static inline fs::path* dir_ = nullptr;
  static inline RunLog* log_ = nullptr;
};

TEST_F(RunFolderTest, RunFolderCarriesItsResolvedScenario) {
  ASSERT_TRUE(fs::exists(*dir_ / "scenario.yaml"));
  const Scenario back = LoadScenarioFile(*dir_ / "scenario.yaml");
  EXPECT_EQ(Fields(back), Fields(log_->scenario));
}

TEST_F(RunFolderTest, ReadBackHasEveryRecord) {
  const RunLog back = ReadRunFolder(*dir_);
  EXPECT_EQ(back.planner, log_->planner);
  EXPECT_EQ(back.status, log_->status);
  EXPECT_EQ(back.message, log_->message);
  // summary.json carries 15 significant digits (11.37 for 1137 * 0.01): equal within a few ULP
  EXPECT_DOUBLE_EQ(back.end_time, log_->end_time);
  EXPECT_DOUBLE_EQ(back.travel_time, log_->travel_time);
  ASSERT_EQ(back.ego.size(), log_->ego.size());
  ASSERT_EQ(back.vehicles.size(), log_->vehicles.size());
  EXPECT_EQ(back.record_times.size(), log_->record_times.size());
  ASSERT_EQ(back.plans.size(), log_->plans.size());
  ASSERT_EQ(back.drivers.size(), log_->drivers.size());
  EXPECT_EQ(back.collisions.size(), log_->collisions.size());
  const std::size_t mid = back.ego.size() / 2;
  EXPECT_NEAR(back.ego[mid].state.position.x, log_->ego[mid].state.position.x, 5e-5);
  EXPECT_NEAR(back.ego[mid].state.speed, log_->ego[mid].state.speed, 5e-5);
  const std::size_t vm = back.vehicles.size() / 2;
  EXPECT_EQ(back.vehicles[vm].id, log_->vehicles[vm].id);
  EXPECT_NEAR(back.vehicles[vm].state.position.y, log_->vehicles[vm].state.position.y, 5e-4);
  EXPECT_EQ(back.vehicles[vm].memory.decision, log_->vehicles[vm].memory.decision);
  for (std::size_t i = 0; i < back.plans.size(); ++i) {
    EXPECT_EQ(back.plans[i].result.cooperating_vehicle, log_->plans[i].result.cooperating_vehicle);
    EXPECT_EQ(back.plans[i].result.predicted_preempt, log_->plans[i].result.predicted_preempt);
    EXPECT_EQ(back.plans[i].result.also_yielding, log_->plans[i].result.also_yielding);
    EXPECT_EQ(back.plans[i].result.candidates.size(), log_->plans[i].result.candidates.size());
    EXPECT_EQ(back.plans[i].result.solve_time_ms, log_->plans[i].result.solve_time_ms);
  }
  for (std::size_t i = 0; i < back.drivers.size(); ++i) {
    EXPECT_EQ(back.drivers[i].id, log_->drivers[i].id);
    EXPECT_EQ(back.drivers[i].actual, log_->drivers[i].actual);
    EXPECT_EQ(back.drivers[i].actual_time, log_->drivers[i].actual_time);
  }
}

TEST_F(RunFolderTest, MetricsOfTheReadBackRunEqualTheInMemoryOnesWithinCsvPrecision) {
  const RunMetrics live = ComputeMetrics(*log_);
  const RunMetrics back = ComputeMetrics(ReadRunFolder(*dir_));
  // positions are written to 1e-4 m (ego) and 1e-3 m (vehicles), speeds to 1e-4 m/s (ego): a
  // PET cell boundary may move by one cell (0.05 m) at most, ~0.01 s at the speeds of a turn;
  // the jerk filter amplifies the 1e-4 m/s speed rounding to ~1e-3 m/s^3
  const std::map<std::string, double> tolerance = {
      {"pet_s", 0.02},
      {"travel_time_s", 0.0},
      {"jerk_mean", 2e-3},
      {"jerk_sd", 2e-3},
      {"jerk_rms", 2e-3},
      {"jerk_share_over_1", 0.03},
      {"jerk_min", 1e-2},
      {"jerk_max", 1e-2},
      {"ttc_min_s", 2e-3},
      {"ttc_min_t", 0.0},
      {"max_decel_mps2", 2e-3},
      {"max_lat_accel_mps2", 2e-3},
      {"planner_median_ms", 0.0},
      {"planner_p99_ms", 0.0},
      {"planner_max_ms", 0.0},
      {"first_zone_t", 0.0},
  };
  const auto a = live.Columns(), b = back.Columns();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].name, b[i].name);
    if (std::isnan(a[i].value)) {
      EXPECT_TRUE(std::isnan(b[i].value)) << a[i].name;
      continue;
    }
    const auto it = tolerance.find(a[i].name);
    const double tol = it == tolerance.end() ? 0.0 : it->second;  // counts and flags: exact
    EXPECT_NEAR(b[i].value, a[i].value, tol + 1e-12) << a[i].name;
  }
  ASSERT_EQ(back.jerk_samples.size(), live.jerk_samples.size());
  ASSERT_EQ(back.predictions.size(), live.predictions.size());
  for (std::size_t i = 0; i < live.predictions.size(); ++i) {
    EXPECT_EQ(back.predictions[i].vehicle_id, live.predictions[i].vehicle_id);
    EXPECT_EQ(back.predictions[i].predicted, live.predictions[i].predicted);
    EXPECT_EQ(back.predictions[i].actual, live.predictions[i].actual);
    EXPECT_EQ(back.predictions[i].order_actual, live.predictions[i].order_actual);
  }
  ASSERT_EQ(back.pets.size(), live.pets.size());
}

TEST_F(RunFolderTest, SummaryCarriesTheMetrics) {
  const std::string summary = Read("summary.json");
  EXPECT_NE(summary.find("\"metrics\""), std::string::npos);
  EXPECT_NE(summary.find("\"pet_s\""), std::string::npos);
  EXPECT_NE(summary.find("\"jerk_samples_mps3\""), std::string::npos);
}

TEST_F(RunFolderTest, MalformedEgoRowNamesFileLineAndColumn) {
  std::string ego = Read("ego.csv");
  // the third line (second data row): replace its y value with a word
  std::size_t at = 0;
  for (int i = 0; i < 2; ++i) at = ego.find('\n', at) + 1;
  const std::size_t c1 = ego.find(',', at), c2 = ego.find(',', c1 + 1), c3 = ego.find(',', c2 + 1);
  ego.replace(c2 + 1, c3 - c2 - 1, "abc");
  const std::string e = ErrorOf(Damaged("ego.csv", ego));
  EXPECT_NE(e.find("ego.csv:3: column y: \"abc\" is not a finite number"), std::string::npos) << e;
}

TEST_F(RunFolderTest, MissingFileIsNamed) {
  const fs::path d = Damaged("plans.jsonl", "");
  fs::remove(d / "plans.jsonl");
  const std::string e = ErrorOf(d);
  EXPECT_NE(e.find("plans.jsonl: cannot be read"), std::string::npos) << e;
}

TEST_F(RunFolderTest, BadPlanLineNamesItsLine) {
  std::string plans = Read("plans.jsonl");
  const std::size_t second = plans.find('\n') + 1;
  plans.insert(second, "{\"t\": 0.05, \"decision\": \"maybe\"}\n");
  const std::string e = ErrorOf(Damaged("plans.jsonl", plans));
  EXPECT_NE(e.find("plans.jsonl:2:"), std::string::npos) << e;
}

TEST_F(RunFolderTest, DriversRowsOutOfStepWithTracksAreRejected) {
  std::string drivers = Read("drivers.csv");
  const std::size_t last = drivers.rfind('\n', drivers.size() - 2);
  drivers.erase(last + 1);  // drop the last row
  const std::string e = ErrorOf(Damaged("drivers.csv", drivers));
  EXPECT_NE(e.find("tracks.csv:"), std::string::npos) << e;
  EXPECT_NE(e.find("has no row in drivers.csv"), std::string::npos) << e;
}

TEST_F(RunFolderTest, BadScenarioYamlGivesItsLine) {
  const std::string e = ErrorOf(Damaged("scenario.yaml", "seed: 1\nduration_s: -4\n"));
  EXPECT_NE(e.find("scenario.yaml:2: duration_s = -4"), std::string::npos) << e;
}

TEST_F(RunFolderTest, ABadSignalPlanInScenarioYamlGivesItsLine) {
  // the signal plan of a run folder is its scenario.yaml's signal: section, read and validated
  // by the scenario loader (score and render read it from there)
  const std::string e =
      ErrorOf(Damaged("scenario.yaml", "seed: 1\nsignal:\n  enabled: true\n  green_s: 0.5\n"));
  EXPECT_NE(e.find("scenario.yaml:4: signal.green_s = 0.5"), std::string::npos) << e;
  const std::string cycle =
      ErrorOf(Damaged("scenario.yaml", "signal:\n  enabled: true\n  cycle_s: 40\n  green_s: 38\n"));
  EXPECT_NE(cycle.find("signal.cycle_s"), std::string::npos) << cycle;
}

TEST_F(RunFolderTest, SignalPlanRoundTripsThroughScenarioYamlAndSceneJson) {
  Scenario s = log_->scenario;
  s.signal.enabled = true;
  s.signal.offset_s = 12.5;
  const std::string yaml = sim::SaveScenarioYaml(s);
  const Scenario back = sim::LoadScenarioText(yaml, "scenario.yaml");
  EXPECT_TRUE(back.signal.enabled);
  EXPECT_DOUBLE_EQ(back.signal.offset_s, 12.5);
  const std::string scene = SceneJson(s);
  EXPECT_NE(scene.find("\"signal\": {\n    \"enabled\": true,\n    \"cycle_s\": 90.0"),
            std::string::npos)
      << scene;
  EXPECT_NE(scene.find("\"offset_s\": 12.5"), std::string::npos) << scene;
}

TEST_F(RunFolderTest, AnInfiniteDurationIsAnInputErrorNamingTheKey) {
  std::string summary = Read("summary.json");
  const std::size_t at = summary.find("\"duration_s\": ");
  ASSERT_NE(at, std::string::npos) << summary;
  summary.replace(at, summary.find(',', at) - at, "\"duration_s\": 1e400");
  const std::string e = ErrorOf(Damaged("summary.json", summary));
  EXPECT_NE(e.find("summary.json:"), std::string::npos) << e;
  EXPECT_NE(e.find("key duration_s = 1e400: expected a finite number"), std::string::npos) << e;
  summary.replace(at, summary.find(',', at) - at, "\"duration_s\": 1e6");
  const std::string late = ErrorOf(Damaged("summary.json", summary));
  EXPECT_NE(late.find("key duration_s = 1e+06: expected a time in [0, 60] s"), std::string::npos)
      << late;
}

TEST_F(RunFolderTest, AnEgoTimeAfterTheRunsEndIsRejected) {
  for (const char* t : {"1e12", "1000000"}) {
    std::string ego = Read("ego.csv");
    const std::size_t last = ego.rfind('\n', ego.size() - 2) + 1;  // the last row
    ego.replace(last, ego.find(',', last) - last, t);
    const std::string e = ErrorOf(Damaged("ego.csv", ego));
    EXPECT_NE(e.find("ego.csv:"), std::string::npos) << e;
    EXPECT_NE(e.find(": column t = " + FormatG(std::stod(t), 6) + ": expected a time in [0, "),
              std::string::npos)
        << e;
  }
}

TEST_F(RunFolderTest, ANegativeVehicleLengthIsRejected) {
  std::string tracks = Read("tracks.csv");
  const std::string header = tracks.substr(0, tracks.find('\n'));
  const auto column = std::count(header.begin(), header.begin() + header.find("length"), ',');
  // the first row of an oncoming vehicle (track 0, the ego, has its size in scenario.yaml)
  std::size_t at = tracks.find("\n1,") + 1;
  ASSERT_NE(at, 0u) << tracks.substr(0, 200);
  const int line = 1 + static_cast<int>(std::count(tracks.begin(), tracks.begin() + at, '\n'));
  for (int c = 0; c < column; ++c) at = tracks.find(',', at) + 1;
  tracks.replace(at, tracks.find_first_of(",\n", at) - at, "-1");
  const std::string e = ErrorOf(Damaged("tracks.csv", tracks));
  EXPECT_NE(e.find("tracks.csv:" + std::to_string(line) +
                   ": column length = -1: expected a size in (0, 20] m"),
            std::string::npos)
      << e;
  // the ego's own length is scenario.yaml's, checked by the scenario loader
  const std::string ego = ErrorOf(Damaged("scenario.yaml", "ego:\n  vehicle:\n    length_m: -1\n"));
  EXPECT_NE(ego.find("scenario.yaml:3: ego.vehicle.length_m = -1"), std::string::npos) << ego;
}

}  // namespace
}  // namespace turnlab::logs
