#include "sim/scenario_loader.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "sim/embedded_scenarios.h"
#include "sim/simulation.h"
#include "world/driver_model.h"
#include "world/traffic.h"

namespace turnlab::sim {
namespace {

const std::string kSource = TURNLAB_SOURCE_DIR;

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Loads `yaml` as "inline.yaml" and expects a ScenarioError whose first diagnostic is on
/// `line` at `field`, with `what()` naming file, line and field and containing `expected`.
void ExpectError(const std::string& yaml, int line, const std::string& field,
                 const std::string& expected) {
  try {
    LoadScenarioText(yaml, "inline.yaml");
    ADD_FAILURE() << "no error for:\n" << yaml;
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), "inline.yaml") << what;
    EXPECT_EQ(e.line(), line) << what;
    EXPECT_EQ(e.field(), field) << what;
    const std::string head =
        "inline.yaml" + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + field;
    EXPECT_EQ(what.rfind(head, 0), 0u) << "expected to start with '" << head << "': " << what;
    EXPECT_NE(what.find(expected), std::string::npos)
        << "expected '" << expected << "' in: " << what;
  }
}

// ---------------------------------------------------------------------------------------------
// shipped scenarios

TEST(ShippedScenarios, DefaultIsTheMediumFlowLeftTurn) {
  const Scenario s = LoadScenarioFile("assets/scenarios/default.yaml");
  EXPECT_TRUE(s.Validate().empty());
  EXPECT_EQ(s.name, "default");
  EXPECT_EQ(s.source, "assets/scenarios/default.yaml");
  EXPECT_EQ(s.seed, 1);
  EXPECT_EQ(s.duration_s, 60.0);
  EXPECT_EQ(s.traffic.flow_rate_vph, 1000.0);
  EXPECT_EQ(s.intersection.oncoming_lanes, 3);
  EXPECT_TRUE(s.traffic.vehicles.empty());
  EXPECT_EQ(s.ego.distance_to_stop_line_m, 25.0);
  EXPECT_EQ(s.ego.speed_mps, 8.0);
  EXPECT_EQ(s.planner.name, "icmp");
}

TEST(ShippedScenarios, LowFlowHas400VehiclesPerHour) {
  const Scenario s = LoadScenarioFile("assets/scenarios/low_flow.yaml");
  EXPECT_TRUE(s.Validate().empty());
  EXPECT_EQ(s.traffic.flow_rate_vph, 400.0);
  EXPECT_EQ(s.planner.name, "icmp");
}

TEST(ShippedScenarios, DensePlatoonListsItsVehiclesWithoutFlow) {
  const Scenario s = LoadScenarioFile("assets/scenarios/dense_platoon.yaml");
  EXPECT_TRUE(s.Validate().empty());
  EXPECT_EQ(s.traffic.flow_rate_vph, 0.0);
  EXPECT_GE(s.traffic.vehicles.size(), 6u);
  EXPECT_LE(s.traffic.vehicles.size(), 9u);
  for (const auto& v : s.traffic.vehicles) {
    EXPECT_GE(v.speed_mps, 12.0);
    EXPECT_LE(v.speed_mps, 14.0);
    EXPECT_TRUE(std::isnan(v.threshold_h_mps2));  // drawn from the population
    EXPECT_EQ(v.noncompliant, -1);
  }
}

// The intent stated in dense_platoon.yaml, unperturbed (the ego stands far back): the inner
// lane's gap between 418 and 419, as the ego waiting at the hold point sees it (418's rear leaves
// the conflict zone, 419's front reaches it), is below the 4.5 s critical gap but above 3 s, and
// lanes 1 and 2 are clear from shortly after 418 until after 419 has passed.
TEST(ShippedScenarios, DensePlatoonHasOneSubcriticalGapInTheInnerLane) {
  const Scenario s = LoadScenarioFile("assets/scenarios/dense_platoon.yaml");
  const world::Intersection x(s.intersection, s.ego.vehicle.box(), s.ego.vehicle.rear_overhang_m);
  world::Traffic traffic(x, s.traffic, RandomStream(static_cast<std::uint64_t>(s.seed)),
                         s.duration_s);
  const VehicleState start = x.EgoStart(s.ego.distance_to_stop_line_m, 0.0);
  world::EgoHistory history;
  world::EgoObservation o;
  o.position = start.position;
  o.yaw = start.yaw;
  world::EgoNow ego;
  ego.footprint = world::Intersection::Footprint(start.pose(), s.ego.vehicle.box(),
                                                 s.ego.vehicle.rear_overhang_m);
  const std::size_t n = traffic.vehicles().size();
  std::vector<double> enter(n, -1.0), leave(n, -1.0);
  const double dt = s.simulation.physics_dt_s;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * dt;
    o.t = t;
    history.Push(o);
    traffic.Step(t, dt, history, ego);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& v = traffic.vehicles()[i];
      const auto& lane = x.oncoming_lanes()[v.lane];
      if (enter[i] < 0.0 && v.s >= lane.zone_in_s) enter[i] = t + dt;
      if (leave[i] < 0.0 && v.s - v.box.length >= lane.zone_out_s) leave[i] = t + dt;
    }
  }
  // the inner lane in order of arrival: the largest lag between one leaving and the next entering
  std::vector<std::size_t> inner;
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_GT(enter[i], 0.0);
    if (traffic.vehicles()[i].lane == 0) inner.push_back(i);
  }
  std::sort(inner.begin(), inner.end(), [&](auto a, auto b) { return enter[a] < enter[b]; });
  double lag = 0.0, lag_start = 0.0, lag_end = 0.0;
  for (std::size_t k = 1; k < inner.size(); ++k) {
    const double g = enter[inner[k]] - leave[inner[k - 1]];
    if (g > lag) {
      lag = g;
      lag_start = leave[inner[k - 1]];
      lag_end = enter[inner[k]];
    }
  }
  EXPECT_GT(lag, 3.0);
  EXPECT_LT(lag, 4.5);
  // no vehicle of lanes 1 and 2 is in its zone during that lag and the second after it
  for (std::size_t i = 0; i < n; ++i) {
    if (traffic.vehicles()[i].lane == 0) continue;
    EXPECT_TRUE(leave[i] < lag_start || enter[i] > lag_end + 1.0)
        << "vehicle " << traffic.vehicles()[i].id << " in lane " << traffic.vehicles()[i].lane
        << " is in its zone from " << enter[i] << " to " << leave[i] << " s";
  }
}

// The other half of that intent: the gap-acceptance planner (critical gap 4.5 s) refuses that
// gap, waits short of the inner lane until the last vehicle of the inner lane has cleared it,
// and then turns without collision. (tests/sim/dense_platoon_test.cpp shows ICMP taking it.)
TEST(ShippedScenarios, DensePlatoonGapPlannerWaitsForTheWholePlatoon) {
  Scenario s = LoadEmbeddedScenario("dense_platoon");
  s.planner.name = "gap";
  const RunLog log = RunScenario(s);
  ASSERT_EQ(log.status, RunStatus::kCompleted) << log.message;
  EXPECT_TRUE(log.collisions.empty());
  const world::Intersection x = MakeIntersection(s);
  const world::OncomingLane& inner = x.oncoming_lanes()[0];
  // the last listed vehicle of the inner lane: its rear leaves the zone at this time
  double last_clear = 0.0;
  for (const auto& v : s.traffic.vehicles) {
    if (v.lane != 0) continue;
    const double to_clear = v.distance_to_stop_line_m + (inner.zone_out_s - inner.stop_line_s) +
                            v.length_m;  // [m] front bumper travel until the rear has left
    last_clear = std::max(last_clear, to_clear / v.speed_mps);
  }
  EXPECT_GT(last_clear, 11.0);
  for (const auto& e : log.ego) {
    if (e.state.t < last_clear) {
      ASSERT_LT(e.path_s, inner.ego_in_s) << "ego entered the inner lane at t = " << e.state.t;
    }
  }
  EXPECT_GT(log.travel_time, last_clear);
}

TEST(EmbeddedScenarios, AreByteCopiesOfTheAssetFiles) {
  const std::vector<std::string_view> names = EmbeddedScenarioNames();
  for (const std::string_view shipped : {"default", "dense_platoon", "gl_like", "low_flow"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), shipped), names.end()) << shipped;
  }
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  for (const auto name : names) {
    EXPECT_EQ(EmbeddedScenario(name),
              ReadText(kSource + "/assets/scenarios/" + std::string(name) + ".yaml"))
        << name;
  }
}

TEST(EmbeddedScenarios, LoadWithAnEmbeddedSourceName) {
  const Scenario s = LoadEmbeddedScenario("default");
  EXPECT_EQ(s.source, "<embedded>/default.yaml");
  EXPECT_EQ(s.traffic.flow_rate_vph, 1000.0);
  EXPECT_THROW(EmbeddedScenario("nope"), std::out_of_range);
}

// ---------------------------------------------------------------------------------------------
// round trip of every field

/// Picks a non-default admissible value for every field, writes the YAML and remembers the
/// values by path. A few fields that cross-field rules tie together get fixed values.
class RoundTripWriter {
 public:
  std::ostringstream yaml;
  std::map<std::string, std::string> written;  // path -> text
  std::vector<std::string> unchanged;          // fields that admit no other value

  void operator()(const FieldInfo& f, double& x) {
    const std::string path = prefix_ + std::string(f.name);
    double value = x;
    if (const auto it = kFixed.find(path); it != kFixed.end()) {
      value = it->second;
    } else {
      const double candidates[] = {x * 1.25 + 0.125, x * 0.75 - 0.125,
                                   (f.range.lo + f.range.hi) / 2};
      for (const double c : candidates) {
        if (std::isfinite(c) && c != x && f.range.Contains(c)) {
          value = c;
          break;
        }
      }
    }
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", value);
    Write(f, path, buf);
  }
  void operator()(const FieldInfo& f, int& x) {
    const std::string path = prefix_ + std::string(f.name);
    int value = x;
    if (const auto it = kFixed.find(path); it != kFixed.end()) {
      value = static_cast<int>(it->second);
    } else {
      value = f.range.Contains(x + 1) ? x + 1 : x - 1;
    }
    Write(f, path, std::to_string(value));
  }
  void operator()(const FieldInfo& f, bool& x) {
    Write(f, prefix_ + std::string(f.name), x ? "false" : "true");
  }
  void operator()(const FieldInfo& f, std::string& x) {
    const std::string path = prefix_ + std::string(f.name);
    std::string value = "round_trip_" + x;
    if (f.choices.size() > 0) {
      value = x;
      for (const auto c : f.choices) {
        if (c != x) value = std::string(c);
      }
      if (value == x) unchanged.push_back(path);
    }
    Write(f, path, value);
  }
  template <class S>
  void Section(std::string_view name, std::string_view /*doc*/, S& sub) {
    yaml << Indent() << name << ":\n";
    const std::string saved = prefix_;
    prefix_ += std::string(name) + ".";
    ++depth_;
    sub.VisitFields(*this);
    --depth_;
    prefix_ = saved;
  }

 private:
  inline static const std::map<std::string, double> kFixed = {
      {"seed", 2},
      {"intersection.approach_lanes", 4},
      {"intersection.exit_lanes", 4},
      {"intersection.oncoming_lanes", 2},
      {"intersection.ego_lane", 1},
      {"intersection.exit_lane", 2},
      {"simulation.physics_dt_s", 0.005},
      {"simulation.planning_dt_s", 0.05},
      {"simulation.record_dt_s", 0.02},
      // max_steer_rate_radps * pair_dt_s within the drivability model's accuracy
      {"planner.icmp.drivability.max_steer_rate_radps", 0.3},
  };
  std::string Indent() const { return std::string(2 * depth_, ' '); }
  void Write(const FieldInfo& f, const std::string& path, const std::string& text) {
    yaml << Indent() << f.name << ": " << text << "\n";
    written[path] = text;
  }
  std::string prefix_;
  int depth_ = 0;
};

/// Reads every field of a scenario back as text, by path.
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

 private:
  std::string prefix_;
};

TEST(ScenarioLoader, EveryFieldRoundTripsWithANonDefaultValue) {
  Scenario defaults;
  RoundTripWriter writer;
  defaults.VisitFields(writer);
  const std::string yaml = writer.yaml.str();
  Scenario loaded;
  ASSERT_NO_THROW(loaded = LoadScenarioText(yaml, "round_trip.yaml")) << yaml;
  FieldCollector got, before;
  loaded.VisitFields(got);
  defaults.VisitFields(before);
  EXPECT_GT(got.values.size(), 90u);
  EXPECT_EQ(got.values.size(), writer.written.size());
  for (const auto& [path, text] : writer.written) {
    EXPECT_EQ(got.values[path], text) << path;
    if (std::find(writer.unchanged.begin(), writer.unchanged.end(), path) ==
        writer.unchanged.end()) {
      EXPECT_NE(got.values[path], before.values[path]) << path << " kept its default";
    }
  }
}

TEST(ScenarioLoader, ListedVehiclesAndLaneSharesRoundTrip) {
  const Scenario s = LoadScenarioText(R"(traffic:
  flow_rate_vph: 600
  lane_shares: [0.5, 0.25, 0.25]
  vehicles:
    - lane: 2
      distance_to_stop_line_m: 40.5
      speed_mps: 12.25
      desired_speed_mps: 13.5
      length_m: 5.5
      width_m: 2.0
      threshold_h_mps2: -0.5
      delay_threshold_s: 2.5
      reaction_time_s: 0.75
      noncompliant: 1
    - {lane: 0, distance_to_stop_line_m: -3}
)",
                                      "vehicles.yaml");
  EXPECT_EQ(s.traffic.lane_shares, (std::vector<double>{0.5, 0.25, 0.25}));
  ASSERT_EQ(s.traffic.vehicles.size(), 2u);
  const world::ExplicitVehicle& a = s.traffic.vehicles[0];
  EXPECT_EQ(a.lane, 2);
  EXPECT_EQ(a.distance_to_stop_line_m, 40.5);
  EXPECT_EQ(a.speed_mps, 12.25);
  EXPECT_EQ(a.desired_speed_mps, 13.5);
  EXPECT_EQ(a.length_m, 5.5);
  EXPECT_EQ(a.width_m, 2.0);
  EXPECT_EQ(a.threshold_h_mps2, -0.5);
  EXPECT_EQ(a.delay_threshold_s, 2.5);
  EXPECT_EQ(a.reaction_time_s, 0.75);
  EXPECT_EQ(a.noncompliant, 1);
  const world::ExplicitVehicle& b = s.traffic.vehicles[1];
  EXPECT_EQ(b.lane, 0);
  EXPECT_EQ(b.distance_to_stop_line_m, -3.0);
  EXPECT_EQ(b.speed_mps, world::ExplicitVehicle{}.speed_mps);  // default kept
  EXPECT_TRUE(std::isnan(b.threshold_h_mps2));                 // drawn
  EXPECT_TRUE(std::isnan(b.reaction_time_s));
  EXPECT_EQ(b.noncompliant, -1);
}

TEST(ScenarioLoader, AbsentKeysKeepDefaultsAndNameIsTheFileStem) {
  const Scenario s = LoadScenarioText("seed: 7\n", "some/dir/my_case.yaml");
  EXPECT_EQ(s.name, "my_case");
  EXPECT_EQ(s.source, "some/dir/my_case.yaml");
  EXPECT_EQ(s.seed, 7);
  FieldCollector got, want;
  Scenario copy = s;
  copy.VisitFields(got);
  Scenario defaults;
  defaults.name = "my_case";
  defaults.seed = 7;
  defaults.VisitFields(want);
  EXPECT_EQ(got.values, want.values);
}

TEST(ScenarioLoader, AcceptsSignsExponentsIntegersAndEmptySections) {
  const Scenario s = LoadScenarioText(
      "duration_s: +1.2e2\nintersection:\n  lane_width_m: 4\nego:\nplanner: {}\n", "x.yaml");
  EXPECT_EQ(s.duration_s, 120.0);
  EXPECT_EQ(s.intersection.lane_width_m, 4.0);
}

// ---------------------------------------------------------------------------------------------
// bad input: each message names the file, the line and the field

TEST(ScenarioLoaderErrors, UnknownTopLevelKeySuggestsTheClosest) {
  ExpectError("name: a\nsede: 3\n", 2, "sede", "unknown key; did you mean seed?");
}

TEST(ScenarioLoaderErrors, KeyWithoutItsUnitSuffixSuggestsTheField) {
  ExpectError("traffic:\n  flow_rate: 900\n", 2, "traffic.flow_rate",
              "unknown key; did you mean flow_rate_vph? (expected one of flow_rate_vph, "
              "min_headway_s,");
}

TEST(ScenarioLoaderErrors, UnknownKeyWithoutNeighbourListsTheKnownKeys) {
  ExpectError("name: a\n\nwhatever: 3\n", 3, "whatever",
              "unknown key; expected one of name, seed, duration_s, intersection, traffic, "
              "signal, ego, planner, simulation");
}

TEST(ScenarioLoaderErrors, UnknownNestedKeyFromFile) {
  const std::string path = "tests/sim/data/unknown_nested_key.yaml";
  try {
    LoadScenarioFile(path);
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), 6);
    EXPECT_EQ(e.field(), "traffic.idm.tau");
    EXPECT_EQ(std::string(e.what()).rfind(path + ":6: traffic.idm.tau: unknown key; expected one "
                                                 "of desired_speed_mps, time_headway_s",
                                          0),
              0u)
        << e.what();
  }
}

TEST(ScenarioLoaderErrors, MisspeltNestedKeySuggestsTheField) {
  ExpectError("intersection:\n  lane_widht_m: 3.5\n", 2, "intersection.lane_widht_m",
              "did you mean lane_width_m?");
}

TEST(ScenarioLoaderErrors, UnknownKeyInAListedVehicle) {
  ExpectError("traffic:\n  vehicles:\n    - lane: 0\n    - lane: 1\n      sped_mps: 3\n", 5,
              "traffic.vehicles[1].sped_mps", "did you mean speed_mps?");
}

TEST(ScenarioLoaderErrors, NegativeLaneWidthFromFile) {
  const std::string path = "tests/sim/data/negative_lane_width.yaml";
  try {
    LoadScenarioFile(path);
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ":5: intersection.lane_width_m = -3.5: expected a number in [2.5, 5]");
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 5);
    EXPECT_EQ(e.field(), "intersection.lane_width_m");
  }
}

TEST(ScenarioLoaderErrors, StringWhereANumberIsExpected) {
  ExpectError("seed: 1\ntraffic:\n  idm:\n    time_headway_s: short\n", 4,
              "traffic.idm.time_headway_s", "= short: expected a number in (0, 10]");
}

TEST(ScenarioLoaderErrors, QuotedNumberIsAString) {
  ExpectError("duration_s: \"60\"\n", 1, "duration_s",
              "expected a number in [1, 3600], got a quoted string");
}

TEST(ScenarioLoaderErrors, SequenceWhereANumberIsExpected) {
  ExpectError("ego:\n  speed_mps: [1, 2]\n", 2, "ego.speed_mps",
              "expected a number in [0, 20], got a sequence");
}

TEST(ScenarioLoaderErrors, MissingValue) {
  ExpectError("ego:\n  speed_mps:\n", 2, "ego.speed_mps", "got nothing (null)");
}

TEST(ScenarioLoaderErrors, NonIntegerForAnIntegerField) {
  ExpectError("intersection:\n  approach_lanes: 2.5\n", 2, "intersection.approach_lanes",
              "= 2.5: expected an integer in [1, 6]");
}

TEST(ScenarioLoaderErrors, IntegerOutOfRange) {
  ExpectError("seed: -4\n", 1, "seed", "= -4: expected an integer in [0, 2147483647]");
}

TEST(ScenarioLoaderErrors, NotANumber) {
  ExpectError("traffic:\n  flow_rate_vph: .nan\n", 2, "traffic.flow_rate_vph",
              "= .nan: expected a number in [0, 3600] (NaN and infinity are not allowed)");
}

TEST(ScenarioLoaderErrors, Infinity) {
  ExpectError("traffic:\n  driver:\n    delay_threshold_s: .inf\n", 3,
              "traffic.driver.delay_threshold_s",
              "= .inf: expected a number in [0, 30] (NaN and infinity are not allowed)");
  ExpectError("ego:\n  vehicle:\n    mass_kg: -.Inf\n", 3, "ego.vehicle.mass_kg",
              "NaN and infinity are not allowed");
  ExpectError("ego:\n  vehicle:\n    mass_kg: 1e999\n", 3, "ego.vehicle.mass_kg",
              "NaN and infinity are not allowed");
}

TEST(ScenarioLoaderErrors, NaNForADrawnTraitSaysHowToDrawIt) {
  ExpectError("traffic:\n  vehicles:\n    - {lane: 0, threshold_h_mps2: .nan}\n", 3,
              "traffic.vehicles[0].threshold_h_mps2",
              "(NaN and infinity are not allowed); leave the key out to draw it from the "
              "population");
}

TEST(ScenarioLoaderErrors, MissingFileNamesThePath) {
  try {
    LoadScenarioFile("tests/sim/data/no_such_scenario.yaml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()),
              "tests/sim/data/no_such_scenario.yaml: cannot open the scenario file: no such file");
    EXPECT_EQ(e.line(), 0);
  }
}

TEST(ScenarioLoaderErrors, DirectoryIsNotAScenario) {
  EXPECT_THROW(LoadScenarioFile("tests/sim/data"), ScenarioError);
}

TEST(ScenarioLoaderErrors, SyntaxErrorGivesTheParserLine) {
  const std::string path = "tests/sim/data/syntax_error.yaml";
  try {
    LoadScenarioFile(path);
    FAIL();
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), path);
    // the flow map opened on line 4 is still open when the parser meets line 5
    EXPECT_GE(e.line(), 4) << what;
    EXPECT_LE(e.line(), 6) << what;
    EXPECT_EQ(what.rfind(path + ":" + std::to_string(e.line()) + ": invalid YAML: ", 0), 0u)
        << what;
  }
  ExpectError("seed: 1\n\tduration_s: 3\n", 2, "", "invalid YAML");
}

TEST(ScenarioLoaderErrors, EmptyDocument) {
  ExpectError("", 1, "", "the scenario is empty");
  EXPECT_THROW(LoadScenarioFile("tests/sim/data/empty.yaml"), ScenarioError);
}

TEST(ScenarioLoaderErrors, TopLevelMustBeAMap) {
  ExpectError("- 1\n- 2\n", 1, "", "expected a map of scenario fields at the top level");
  ExpectError("seed: 1\n---\nseed: 2\n", 3, "", "expected one YAML document, found a second one");
}

TEST(ScenarioLoaderErrors, SectionMustBeAMap) {
  ExpectError("seed: 1\ntraffic: 900\n", 2, "traffic", "expected a map of the section's fields");
}

TEST(ScenarioLoaderErrors, DuplicateKey) {
  ExpectError("seed: 1\nduration_s: 30\nseed: 2\n", 3, "seed",
              "duplicate key (first given on line 1)");
}

TEST(ScenarioLoaderErrors, PlannerNameNotAmongTheChoices) {
  ExpectError("planner:\n  name: gpa\n", 2, "planner.name", "= gpa: expected one of ");
  ExpectError("planner:\n  name: gpa\n", 2, "planner.name", "gap");
  ExpectError("planner:\n  name: gpa\n", 2, "planner.name", "(did you mean gap?)");
  ExpectError("planner:\n  name: magic\n", 2, "planner.name", "= magic: expected one of ");
}

TEST(ScenarioLoaderErrors, ASecondSignOrAStrTagIsNotANumber) {
  ExpectError("seed: +-1\n", 1, "seed", "expected an integer");
  ExpectError("duration_s: +-30\n", 1, "duration_s", "expected a number");
  ExpectError("duration_s: !!str 30\n", 1, "duration_s", "got a quoted string");
}

TEST(ScenarioLoaderErrors, ANameThatWouldWriteOutsideTheOutFolder) {
  ExpectError("name: ../../x\n", 1, "name", "expected 1 to 120 bytes of UTF-8 without '/'");
  ExpectError("name: /tmp/x\n", 1, "name", "expected 1 to 120 bytes");
  ExpectError("name: \"..\"\n", 1, "name", "not '.' or '..'");
}

TEST(ScenarioLoaderErrors, AFifoIsNotAScenarioFile) {
  const std::string fifo = ::testing::TempDir() + "/turnlab_fifo_" + std::to_string(getpid());
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  try {
    LoadScenarioFile(fifo);  // must not block waiting for a writer
    ADD_FAILURE() << "no error for a FIFO";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
  std::remove(fifo.c_str());
}

TEST(ScenarioLoaderErrors, AFileHoldingOnlyACommaIsRejectedNotParsedForever) {
  // yaml-cpp 0.7's LoadAll never returns on ",": the loader reads one document with Load
  ExpectError(",", 1, "", "the scenario is empty");
  ExpectError("seed: 1\n,\n", 2, "", "invalid YAML");
}

TEST(ScenarioLoaderErrors, ThousandsOfProblemsGiveABoundedMessage) {
  // 3 000 listed vehicles at one spot: checked in n log n, reported once per overlap, and the
  // message shows the first 50 problems and counts the rest
  std::string many = "traffic:\n  flow_rate_vph: 0\n  vehicles:\n";
  for (int i = 0; i < 3000; ++i) many += "    - {lane: 0, distance_to_stop_line_m: 50}\n";
  try {
    LoadScenarioText(many, "many.yaml");
    ADD_FAILURE() << "no error for overlapping vehicles";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.diagnostics().size(), 2999u);
    const std::string what = e.what();
    EXPECT_NE(what.find("(and 2949 more problems)"), std::string::npos) << what.substr(0, 300);
    EXPECT_LT(what.size(), 20000u);
  }
  // 100 000 unknown keys: a linear duplicate check, and again a bounded message
  std::string keys;
  for (int i = 0; i < 100000; ++i) keys += "k" + std::to_string(i) + ": 1\n";
  try {
    LoadScenarioText(keys, "keys.yaml");
    ADD_FAILURE() << "no error for unknown keys";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.diagnostics().size(), 100000u);
    EXPECT_NE(std::string(e.what()).find("(and 99950 more problems)"), std::string::npos);
  }
}

// Values that validate used to accept and that then made the run fail, hang or run silently
// with an absurd car: each is now an error at its line.
TEST(ScenarioLoaderErrors, ValuesARunCannotUseAreRejectedByValidation) {
  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      // prefill of ~1e10 vehicles
      {"traffic:\n  idm:\n    desired_speed_mps: 1e-9\n", "traffic.idm.desired_speed_mps",
       "expected a number in [2, 40]"},
      // grids and budgets whose cost grows with them
      {"planner:\n  icmp:\n    speed:\n      speed_grid: 2147483647\n",
       "planner.icmp.speed.speed_grid", "expected an integer in [0, 100]"},
      {"planner:\n  icmp:\n    speed:\n      time_grid: 1000000\n", "planner.icmp.speed.time_grid",
       "expected an integer in [2, 200]"},
      {"planner:\n  icmp:\n    path:\n      path_samples: 100000000\n",
       "planner.icmp.path.path_samples", "expected an integer in [2, 1000]"},
      {"planner:\n  icmp:\n    path:\n      check_samples: 100000000\n",
       "planner.icmp.path.check_samples", "expected an integer in [10, 10000]"},
      {"planner:\n  icmp:\n    path:\n      constraint_samples: 100000000\n",
       "planner.icmp.path.constraint_samples", "expected an integer in [4, 1000]"},
      {"planner:\n  icmp:\n    t_max_s: 1e300\n", "planner.icmp.t_max_s",
       "expected a number in (0, 60]"},
      // the ego car
      {"ego:\n  vehicle:\n    height_m: 1e-9\n", "ego.vehicle.height_m",
       "expected a number in [1, 4]"},
      {"ego:\n  vehicle:\n    rear_overhang_m: 100\n", "ego.vehicle.rear_overhang_m",
       "expected a number in [0, 3]"},
      {"ego:\n  vehicle:\n    mass_kg: 1e300\n", "ego.vehicle.mass_kg",
       "expected a number in [500, 10000]"},
      {"ego:\n  vehicle:\n    track_m: 1e4\n", "ego.vehicle.track_m",
       "expected a number in [1, 3]"},
      {"ego:\n  vehicle:\n    wheelbase_m: 50\n", "ego.vehicle.wheelbase_m",
       "expected a number in [1.5, 8]"},
      {"ego:\n  vehicle:\n    width_m: 1e5\n", "ego.vehicle.width_m",
       "expected a number in [1, 3]"},
      {"planner:\n  gap:\n    critical_gap_s: 1e300\n", "planner.gap.critical_gap_s",
       "expected a number in (0, 20]"},
      {"planner:\n  pf:\n    limits:\n      jerk_min: -1e300\n", "planner.pf.limits.jerk_min",
       "expected a number in [-50, 0)"},
  };
  for (const auto& [yaml, field, expected] : cases) {
    const int line = static_cast<int>(std::count(yaml.begin(), yaml.end(), '\n'));
    ExpectError(yaml, line, field, expected);
  }
}

TEST(ScenarioLoaderErrors, RulesBetweenTheCarsFieldsAreValidationsNotRunFailures) {
  // each field in range, together impossible: the rear axle behind the rear bumper
  ExpectError("ego:\n  vehicle:\n    rear_overhang_m: 2.5\n", 3, "ego.vehicle.rear_overhang_m",
              "expected at most length_m - wheelbase_m = 2");
  ExpectError("ego:\n  vehicle:\n    track_m: 2.5\n", 3, "ego.vehicle.track_m",
              "expected at most width_m = 1.85");
  ExpectError("ego:\n  vehicle:\n    cg_height_m: 1.9\n", 3, "ego.vehicle.cg_height_m",
              "expected below height_m = 1.45");
}

TEST(ScenarioLoaderErrors, APotentialFieldWhoseCycleCostIsUnboundedIsRejectedSayingWhy) {
  // each in range, together 1000 steps x 801 jerks per cycle: minutes per run
  ExpectError(
      "planner:\n  pf:\n    step_s: 0.01\n    horizon_s: 10\n    jerk_step_mps3: 0.01\n", 3,
      "planner.pf.step_s",
      "horizon_s / step_s x jerks of the grid = 801000 rollout steps per cycle; expected at "
      "most 20000");
  ExpectError("planner:\n  icmp:\n    speed:\n      time_grid: 200\n      speed_grid: 100\n", 5,
              "planner.icmp.speed.speed_grid",
              "time_grid x (speed_grid + 1) = 200 x 101 profiles per conflict point; expected at "
              "most 2000");
}

TEST(ScenarioLoader, ClosedChoicesAreReadOnceIntoEnums) {
  const Scenario s = LoadScenarioText(
      "planner:\n  icmp:\n    conflict_model: nominal\n    drivability:\n      model: bullet\n",
      "choices.yaml");
  EXPECT_EQ(s.planner.icmp.conflict_model, planner::ConflictModel::kNominal);
  EXPECT_EQ(s.planner.icmp.drivability.model, planner::DrivabilityModel::kBullet);
  const std::string saved = SaveScenarioYaml(s);
  EXPECT_NE(saved.find("conflict_model: \"nominal\""), std::string::npos) << saved;
  EXPECT_NE(saved.find("model: \"bullet\""), std::string::npos) << saved;
  ExpectError("planner:\n  icmp:\n    conflict_model: nomnal\n", 3, "planner.icmp.conflict_model",
              "(did you mean nominal?)");
  ExpectError("planner:\n  icmp:\n    drivability:\n      model: dynamic\n", 4,
              "planner.icmp.drivability.model", "expected one of kinematic, bullet");
}

TEST(ScenarioLoaderErrors, ListedVehicleWithALaneOutOfRange) {
  ExpectError("traffic:\n  vehicles:\n    - {lane: 0}\n    - {lane: 9}\n", 4,
              "traffic.vehicles[1].lane", "= 9: expected an integer in [0, 5]");
}

TEST(ScenarioLoaderErrors, ListedVehicleInALaneTheEgoDoesNotCross) {
  // lane 2 is admissible in general but this intersection has two crossed lanes (rule of
  // TrafficParams::Validate, mapped back to the line of the vehicle's lane key)
  ExpectError(
      "intersection:\n  oncoming_lanes: 2\ntraffic:\n  vehicles:\n    - lane: 0\n"
      "      speed_mps: 10\n    - speed_mps: 10\n      lane: 2\n",
      8, "traffic.vehicles[1].lane", "= 2: expected a crossed oncoming lane below 2");
}

TEST(ScenarioLoaderErrors, ListedVehicleBeyondTheSimulatedLeg) {
  ExpectError("traffic:\n  vehicles:\n    - {lane: 0, distance_to_stop_line_m: 170}\n", 3,
              "traffic.vehicles[0].distance_to_stop_line_m",
              "= 170: expected at most intersection.approach_length_m (150)");
}

TEST(ScenarioLoaderErrors, OverlappingListedVehicles) {
  ExpectError(
      "traffic:\n  vehicles:\n    - {lane: 1, distance_to_stop_line_m: 40}\n"
      "    - {lane: 1, distance_to_stop_line_m: 43}\n",
      4, "traffic.vehicles[1].distance_to_stop_line_m", "overlaps traffic.vehicles[0] in lane 1");
}

TEST(ScenarioLoaderErrors, ListedVehiclesMustBeASequenceOfMaps) {
  ExpectError("traffic:\n  vehicles: {lane: 0}\n", 2, "traffic.vehicles",
              "expected a sequence of vehicles (maps), got a map");
  ExpectError("traffic:\n  vehicles:\n    - 3\n", 3, "traffic.vehicles[0]",
              "expected a map of vehicle fields, got a scalar");
}

TEST(ScenarioLoaderErrors, LaneSharesNotSummingToOne) {
  ExpectError("seed: 3\ntraffic:\n  flow_rate_vph: 600\n  lane_shares: [0.5, 0.3, 0.3]\n", 4,
              "traffic.lane_shares", "expected shares summing to 1");
}

TEST(ScenarioLoaderErrors, LaneShareOutOfRange) {
  ExpectError("traffic:\n  lane_shares:\n    - 0.5\n    - 0.75\n    - -0.25\n", 5,
              "traffic.lane_shares[2]", "= -0.25: expected a number in [0, 1]");
}

TEST(ScenarioLoaderErrors, CrossFieldRuleMapsToTheLineOfItsField) {
  ExpectError("traffic:\n  driver:\n    reaction_time_min_s: 1.5\n    reaction_time_max_s: 1.0\n",
              4, "traffic.driver.reaction_time_max_s", "expected >= driver.reaction_time_min_s");
  // a rule on a field left at its default points at the enclosing section
  ExpectError("seed: 1\nsimulation:\n  physics_dt_s: 0.015\n", 2, "simulation.planning_dt_s",
              "expected a whole multiple of physics_dt_s");
}

TEST(ScenarioLoaderErrors, EveryFieldErrorIsReportedInFileOrder) {
  try {
    LoadScenarioText("ego:\n  speed_mps: -1\nseed: x\nbogus: 1\n", "many.yaml");
    FAIL();
  } catch (const ScenarioError& e) {
    ASSERT_EQ(e.diagnostics().size(), 3u) << e.what();
    EXPECT_EQ(e.diagnostics()[0].line, 2);
    EXPECT_EQ(e.diagnostics()[1].line, 3);
    EXPECT_EQ(e.diagnostics()[2].line, 4);
    EXPECT_EQ(std::string(e.what()),
              "many.yaml:2: ego.speed_mps = -1: expected a number in [0, 20]\n"
              "many.yaml:3: seed = x: expected an integer in [0, 2147483647]\n"
              "many.yaml:4: bogus: unknown key; expected one of name, seed, duration_s, "
              "intersection, traffic, signal, ego, planner, simulation");
  }
}

// Truncating a valid file anywhere, or replacing any one character, yields a scenario or a
// ScenarioError with a message, never another exception or a crash.
TEST(ScenarioLoaderErrors, DamagedFilesGiveScenarioErrorsOnly) {
  const std::string text(EmbeddedScenario("dense_platoon"));
  int errors = 0, loaded = 0;
  auto attempt = [&](const std::string& yaml) {
    try {
      LoadScenarioText(yaml, "damaged.yaml");
      ++loaded;
    } catch (const ScenarioError& e) {
      ++errors;
      EXPECT_EQ(std::string(e.what()).rfind("damaged.yaml", 0), 0u) << e.what();
      EXPECT_FALSE(e.message().empty());
    } catch (const std::exception& e) {
      ADD_FAILURE() << "unexpected exception " << e.what() << " for:\n" << yaml;
    }
  };
  for (std::size_t n = 0; n < text.size(); n += 7) attempt(text.substr(0, n));
  for (std::size_t i = 0; i < text.size(); i += 13) {
    for (const char c : {':', '[', 'x', '\t', '"'}) {
      std::string damaged = text;
      damaged[i] = c;
      attempt(damaged);
    }
  }
  EXPECT_GT(errors, 100);
  EXPECT_GT(loaded, 10);
}

// ---------------------------------------------------------------------------------------------
// reference and docs

/// Every field path of a default scenario, listed vehicles as "traffic.vehicles[i].FIELD".
std::vector<std::string> AllFieldPaths() {
  FieldCollector c;
  Scenario s;
  s.VisitFields(c);
  std::vector<std::string> paths;
  for (const auto& [path, value] : c.values) paths.push_back(path);
  paths.push_back("traffic.lane_shares");
  paths.push_back("traffic.vehicles");
  FieldCollector v;
  world::ExplicitVehicle e;
  e.VisitFields(v);
  for (const auto& [path, value] : v.values) paths.push_back("traffic.vehicles[i]." + path);
  return paths;
}

TEST(ScenarioReference, ListsEveryFieldWithUnitDefaultAndRange) {
  const std::string ref = ScenarioReference();
  for (const auto& path : AllFieldPaths()) {
    EXPECT_NE(ref.find("| `" + path + "` |"), std::string::npos) << path;
  }
  EXPECT_NE(ref.find("| `intersection.lane_width_m` | number | m | 3.5 | [2.5, 5] | lane width |"),
            std::string::npos)
      << ref;
  const std::string planner_row =
      "| `planner.name` | string | - | `" + Scenario{}.planner.name + "` | ";
  const std::size_t row = ref.find(planner_row);
  ASSERT_NE(row, std::string::npos) << ref;
  EXPECT_NE(ref.find("`gap`", row + planner_row.size()), std::string::npos);
  EXPECT_NE(ref.find("| `traffic.vehicles[i].threshold_h_mps2` | number | m/s^2 | drawn |"),
            std::string::npos);
}

// docs/scenario-format.md carries the generated reference between two markers. Run this test
// with TURNLAB_UPDATE_DOCS=1 to rewrite that part of the file after changing a field.
TEST(ScenarioReference, DocsCarryTheCurrentReference) {
  const std::string path = kSource + "/docs/scenario-format.md";
  const std::string begin = "<!-- BEGIN GENERATED REFERENCE (ScenarioReference()) -->\n";
  const std::string end = "<!-- END GENERATED REFERENCE -->";
  std::string doc = ReadText(path);
  const std::size_t b = doc.find(begin);
  const std::size_t e = doc.find(end);
  ASSERT_NE(b, std::string::npos) << path << " lacks the begin marker";
  ASSERT_NE(e, std::string::npos) << path << " lacks the end marker";
  ASSERT_LT(b, e);
  const std::string current = doc.substr(b + begin.size(), e - b - begin.size());
  const std::string generated = "\n" + ScenarioReference();
  if (const char* update = std::getenv("TURNLAB_UPDATE_DOCS");
      update && std::string(update) == "1") {
    doc.replace(b + begin.size(), e - b - begin.size(), generated);
    std::ofstream(path, std::ios::binary) << doc;
    return;
  }
  EXPECT_EQ(current, generated)
      << "docs/scenario-format.md is stale: run sim_scenario_loader_test with "
         "TURNLAB_UPDATE_DOCS=1 from the source root";
}

TEST(ScenarioReference, DocsExampleLoads) {
  const std::string doc = ReadText(kSource + "/docs/scenario-format.md");
  const std::size_t section = doc.find("## A complete example");
  ASSERT_NE(section, std::string::npos);
  const std::string open = "```yaml\n";
  const std::size_t b = doc.find(open, section);
  const std::size_t e = doc.find("```\n", b + open.size());
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(e, std::string::npos);
  const Scenario s =
      LoadScenarioText(doc.substr(b + open.size(), e - b - open.size()), "scenario-format.md");
  EXPECT_EQ(s.name, "example");
  EXPECT_EQ(s.traffic.lane_shares.size(), 3u);
  EXPECT_EQ(s.traffic.vehicles.size(), 1u);
}

}  // namespace
}  // namespace turnlab::sim
