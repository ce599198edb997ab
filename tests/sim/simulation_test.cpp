#include "sim/simulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "eval/metrics.h"
#include "logs/outputs.h"
#include "planner/baselines/gap_acceptance.h"

namespace turnlab::sim {
namespace {
using turnlab::logs::DriversCsv;
using turnlab::logs::EgoCsv;
using turnlab::logs::TracksCsv;
using turnlab::logs::WriteRunOutputs;

Scenario MediumFlow() {
  Scenario s;
  s.name = "medium";
  s.seed = 3;
  s.duration_s = 60.0;
  s.traffic.flow_rate_vph = 900.0;
  s.planner.name = "gap";
  return s;
}

TEST(Simulation, GapAcceptanceCompletesTheTurnWithoutCollision) {
  const RunLog log = RunScenario(MediumFlow());
  EXPECT_EQ(log.status, RunStatus::kCompleted) << log.message;
  EXPECT_GT(log.travel_time, 3.0);
  EXPECT_TRUE(log.collisions.empty());
  EXPECT_FALSE(log.plans.empty());
  // 10 Hz planning, 100 Hz physics
  EXPECT_NEAR(log.plans[1].t - log.plans[0].t, 0.1, 1e-9);
  EXPECT_NEAR(log.ego[1].state.t - log.ego[0].state.t, 0.01, 1e-9);
}

TEST(Simulation, EmptyRoadTurnsWithoutStopping) {
  Scenario s = MediumFlow();
  s.traffic.flow_rate_vph = 0.0;
  const RunLog log = RunScenario(s);
  ASSERT_EQ(log.status, RunStatus::kCompleted) << log.message;
  double min_speed = 1e9;
  for (const auto& e : log.ego) min_speed = std::min(min_speed, e.state.speed);
  EXPECT_GT(min_speed, 3.0);
}

TEST(Simulation, RunOutDrivesOnPastTheExitLineAndEndsThere) {
  Scenario s = MediumFlow();
  s.intersection.exit_length_m = 60.0;
  s.simulation.run_out_m = 50.0;
  const RunLog log = RunScenario(s);
  ASSERT_EQ(log.status, RunStatus::kCompleted) << log.message;
  const world::Intersection inter = MakeIntersection(s);
  ASSERT_GT(log.travel_time, 0.0);
  EXPECT_GE(log.ego.back().path_s, inter.exit_line_s() + 50.0);
  EXPECT_LT(log.ego.back().path_s, inter.exit_line_s() + 50.5);
  EXPECT_GT(log.end_time, log.travel_time + 50.0 / s.simulation.run_out_speed_mps);
  // the same run without the run-out ends at D at the same time
  Scenario at_d = s;
  at_d.simulation.run_out_m = 0.0;
  const RunLog short_log = RunScenario(at_d);
  EXPECT_DOUBLE_EQ(short_log.travel_time, log.travel_time);
  EXPECT_DOUBLE_EQ(short_log.end_time, log.travel_time);
}

TEST(Simulation, RunOutLongerThanTheExitLegIsRejected) {
  Scenario s = MediumFlow();
  s.simulation.run_out_m = 50.0;  // the default exit leg has 40 - 4 m past D
  const auto errors = s.Validate();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("simulation.run_out_m"), std::string::npos) << errors[0];
  s.intersection.exit_length_m = 59.0;
  EXPECT_TRUE(s.Validate().empty());
}

// The signal study's setting: the ego 50 m before its stop line at 8 m/s, `cycle_t` [s] into
// the 90 s cycle at t = 0 (green [0, 38), yellow [38, 43), all red [43, 45), red to 90).
Scenario AtSignal(const std::string& planner, double cycle_t, double flow) {
  Scenario s = MediumFlow();
  s.planner.name = planner;
  s.duration_s = 120.0;
  s.traffic.flow_rate_vph = flow;
  s.intersection.exit_length_m = 60.0;
  s.simulation.run_out_m = 50.0;
  s.ego.distance_to_stop_line_m = 50.0;
  s.signal.enabled = true;
  s.signal.offset_s = std::fmod(90.0 - cycle_t, 90.0);
  return s;
}

TEST(SignalRuns, NoPlannerPassesItsStopLineOnRed) {
  for (const char* planner : {"icmp", "pf", "gap"}) {
    const Scenario s = AtSignal(planner, 50.0, 600.0);  // red on arrival, green at t = 40 s
    const RunLog log = RunScenario(s);
    ASSERT_EQ(log.status, RunStatus::kCompleted) << planner << ": " << log.message;
    EXPECT_TRUE(log.collisions.empty()) << planner;
    const double line = MakeIntersection(s).ego_stop_line_s();  // front bumper at the line
    double closest = 1e9;
    for (std::size_t k = 1; k < log.ego.size(); ++k) {
      const EgoSample& e = log.ego[k];
      if (s.signal.StateAt(e.state.t).phase != world::SignalPhase::kRed) continue;
      // on red the line is not crossed; an ego that entered on green and still waits in the
      // box when the next red begins clears it (the oncoming traffic has red too)
      const bool crosses = log.ego[k - 1].path_s <= line && e.path_s > line;
      ASSERT_FALSE(crosses) << planner << " at t = " << e.state.t;
      if (e.path_s <= line) closest = std::min(closest, line - e.path_s);
    }
    EXPECT_LT(closest, 1.5) << planner;  // it waited at the line (1 m short of it)
    EXPECT_GT(log.travel_time, 40.0) << planner;
    EXPECT_NE(eval::ComputeMetrics(log).turn_phase, "none") << planner;
  }
}

TEST(SignalRuns, AnEgoWaitingInTheBoxClearsInTheYellowOrAllRedOnceTheStreamStops) {
  // 1400 veh/h, 13 s of green left on arrival: no planner finds its gap in the green; each
  // passes its stop line on green, waits in the box, and turns once the stream has stopped
  for (const char* planner : {"icmp", "pf", "gap"}) {
    const Scenario s = AtSignal(planner, 25.0, 1400.0);
    const RunLog log = RunScenario(s);
    ASSERT_EQ(log.status, RunStatus::kCompleted) << planner << ": " << log.message;
    EXPECT_TRUE(log.collisions.empty()) << planner;
    const eval::RunMetrics m = eval::ComputeMetrics(log);
    EXPECT_TRUE(m.turn_phase == "yellow" || m.turn_phase == "red") << planner << m.turn_phase;
    EXPECT_GE(m.turn_cycle_s, 38.0) << planner;
    EXPECT_LT(m.turn_cycle_s, 45.0) << planner;  // in the yellow or the all-red
    EXPECT_TRUE(m.no_conflict || m.pet_s > 1.0) << planner << " PET " << m.pet_s;
    // it was past its stop line when the yellow began (t = 13 s)
    const auto at_yellow = std::find_if(log.ego.begin(), log.ego.end(),
                                        [](const EgoSample& e) { return e.state.t >= 13.0; });
    ASSERT_NE(at_yellow, log.ego.end());
    EXPECT_GT(at_yellow->path_s, MakeIntersection(s).ego_stop_line_s()) << planner;
    EXPECT_TRUE(std::isfinite(m.travel_time_far_s)) << planner;
  }
}

TEST(Simulation, SameScenarioAndSeedGiveByteIdenticalTracks) {
  const RunLog a = RunScenario(MediumFlow());
  const RunLog b = RunScenario(MediumFlow());
  EXPECT_EQ(TracksCsv(a), TracksCsv(b));
  EXPECT_EQ(EgoCsv(a), EgoCsv(b));
  EXPECT_EQ(DriversCsv(a), DriversCsv(b));
  Scenario other = MediumFlow();
  other.seed = 4;
  EXPECT_NE(TracksCsv(a), TracksCsv(RunScenario(other)));
}

TEST(Simulation, TimeoutWhenTheDurationIsTooShort) {
  Scenario s = MediumFlow();
  s.duration_s = 2.0;
  const RunLog log = RunScenario(s);
  EXPECT_EQ(log.status, RunStatus::kTimeout);
  EXPECT_LT(log.travel_time, 0.0);
  EXPECT_NEAR(log.end_time, 2.0, 1e-9);
}

}  // namespace
}  // namespace turnlab::sim

namespace turnlab::sim {
namespace {

// A planner that fails at t = 2 s, to check that a run failing midway keeps what it recorded.
class FailingPlanner final : public planner::Planner {
 public:
  explicit FailingPlanner(const world::Intersection& x) : inner_(x, {}) {}
  std::string_view name() const override { return "failing"; }
  planner::PlanResult Plan(const planner::PlanningSnapshot& s) override {
    if (s.t >= 2.0 - 1e-9) throw std::runtime_error("planner failed on purpose");
    return inner_.Plan(s);
  }

 private:
  planner::GapAcceptancePlanner inner_;
};

TEST(Simulation, RunFailingMidwayKeepsWhatItRecorded) {
  Scenario s;
  s.name = "failing";
  s.planner.name = "gap";
  const RunLog log = RunScenario(
      s, [](const world::Intersection& x) { return std::make_unique<FailingPlanner>(x); });
  EXPECT_EQ(log.status, RunStatus::kError);
  EXPECT_NE(log.message.find("on purpose"), std::string::npos);
  ASSERT_FALSE(log.ego.empty());
  EXPECT_NEAR(log.ego.back().state.t, 1.99, 1e-6);
  EXPECT_EQ(log.plans.size(), 20u);
  EXPECT_FALSE(log.drivers.empty());

  const auto dir = std::filesystem::temp_directory_path() / "turnlab_failing_run";
  std::filesystem::remove_all(dir);
  const auto files = WriteRunOutputs(log, dir);
  EXPECT_EQ(files.size(), 6u);  // scenario.yaml and the five logs
  std::ifstream summary(dir / "summary.json");
  const std::string text((std::istreambuf_iterator<char>(summary)), {});
  EXPECT_NE(text.find("\"status\": \"error\""), std::string::npos);
  std::ifstream tracks(dir / "tracks.csv");
  int lines = 0;
  for (std::string line; std::getline(tracks, line);) ++lines;
  EXPECT_GT(lines, 20);  // header + 20 recording instants of the ego at least
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace turnlab::sim
