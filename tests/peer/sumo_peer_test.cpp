// Runs Debian's sumo and netconvert (scripts/install-deps.sh installs them).
#include "peer/sumo_peer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <pugixml.hpp>

#include "common/error.h"
#include "eval/metrics.h"
#include "logs/outputs.h"
#include "peer/sumo_export.h"
#include "peer/sumo_outputs.h"
#include "sim/simulation.h"
#include "world/traffic.h"

namespace turnlab::peer {
namespace {

namespace fs = std::filesystem;

sim::Scenario Small(bool signal) {
  sim::Scenario s;
  s.name = "peer-small";
  s.seed = 5;
  s.duration_s = 40.0;
  s.traffic.flow_rate_vph = 600.0;
  s.intersection.approach_length_m = 80.0;
  s.ego.distance_to_stop_line_m = 30.0;
  s.signal.enabled = signal;
  s.signal.cycle_s = 40.0;
  s.signal.green_s = 15.0;
  s.signal.offset_s = 3.0;
  return s;
}

fs::path TempDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("turnlab_peer_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(d);
  return d;
}

TEST(SumoPeer, NetconvertKeepsTheLanesStopLinesAndSignal) {
  const sim::Scenario s = Small(true);
  const fs::path dir = TempDir("net");
  RunSumoPeer(s, {}, dir);
  pugi::xml_document net;
  ASSERT_TRUE(net.load_file((dir / "net.net.xml").c_str()));
  const world::Intersection x = sim::MakeIntersection(s);
  const double l = x.stop_line_distance(), w = s.intersection.lane_width_m;
  const auto lane = [&](const std::string& id) {
    const std::string edge = id.substr(0, id.rfind('_'));
    return net.child("net")
        .find_child_by_attribute("edge", "id", edge.c_str())
        .find_child_by_attribute("lane", "id", id.c_str());
  };
  const auto shape = [](const pugi::xml_node& n) {
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    std::sscanf(n.attribute("shape").as_string(), "%lf,%lf %lf,%lf", &x0, &y0, &x1, &y1);
    return std::array<double, 4>{x0, y0, x1, y1};
  };
  // each oncoming lane on turnlab's centreline, from its start to its stop line
  for (const world::OncomingLane& o : x.oncoming_lanes()) {
    const pugi::xml_node n = lane("N_in_" + std::to_string(SumoLane(o.index, 3)));
    ASSERT_TRUE(n) << o.index;
    const auto p = shape(n);
    EXPECT_NEAR(p[0], o.center_x, 0.01);
    EXPECT_NEAR(p[1], o.start.y, 0.01);
    EXPECT_NEAR(p[3], l, 0.01);
    EXPECT_NEAR(n.attribute("width").as_double(), w, 1e-9);
    EXPECT_NEAR(n.attribute("length").as_double(), s.intersection.approach_length_m, 0.01);
  }
  const auto ego = shape(lane("S_in_" + std::to_string(SumoLane(s.intersection.ego_lane, 3))));
  EXPECT_NEAR(ego[0], x.ego_lane_x(), 0.01);
  EXPECT_NEAR(ego[3], -l, 0.01);
  const auto exit = shape(lane("W_out_" + std::to_string(SumoLane(s.intersection.exit_lane, 3))));
  EXPECT_NEAR(exit[1], x.exit_lane_y(), 0.01);
  EXPECT_NEAR(exit[0], -l, 0.01);
  EXPECT_NEAR(exit[2], x.nominal_path().points().back().position.x, 0.01);
  // SUMO's signal switches when world::SignalPlan says
  pugi::xml_document states;
  ASSERT_TRUE(states.load_file((dir / "signal_states.xml").c_str()));
  int greens = 0;
  for (const pugi::xml_node st : states.child("tlsStates").children("tlsState")) {
    const double t = st.attribute("time").as_double();
    const std::string state = st.attribute("state").as_string();
    const world::SignalPhase phase = s.signal.StateAt(t + 1e-6).phase;
    EXPECT_EQ(state[0], phase == world::SignalPhase::kGreen    ? 'G'
                        : phase == world::SignalPhase::kYellow ? 'y'
                                                               : 'r')
        << "t = " << t;
    greens += state[0] == 'G' ? 1 : 0;
  }
  EXPECT_GE(greens, 1);
  fs::remove_all(dir);
}

TEST(SumoPeer, RunStartsFromTurnlabsStatesAndCompletesTheTurn) {
  sim::Scenario s = Small(false);
  s.intersection.approach_length_m = 150.0;  // a prefilled road
  s.traffic.flow_rate_vph = 900.0;
  const fs::path dir = TempDir("run");
  const sim::RunLog log = RunSumoPeer(s, {}, dir);
  EXPECT_EQ(log.planner, "sumo");
  ASSERT_EQ(log.status, sim::RunStatus::kCompleted) << log.message;
  EXPECT_GT(log.travel_time, 2.0);
  EXPECT_TRUE(log.collisions.empty());
  // the ego at 100 Hz from where turnlab's ego starts
  const world::Intersection x = sim::MakeIntersection(s);
  const VehicleState start = x.EgoStart(s.ego.distance_to_stop_line_m, s.ego.speed_mps);
  ASSERT_GT(log.ego.size(), 100u);
  EXPECT_NEAR(log.ego[1].state.t - log.ego[0].state.t, 0.01, 1e-9);
  EXPECT_NEAR(log.ego[0].state.position.x, start.position.x, 0.01);
  EXPECT_NEAR(log.ego[0].state.position.y, start.position.y, 0.01);
  EXPECT_NEAR(log.ego[0].state.speed, s.ego.speed_mps, 1e-6);
  // every oncoming vehicle on the road at t = 0 where turnlab puts it
  const world::Traffic traffic = sim::MakeTraffic(s, x);
  int at_start = 0;
  for (const world::OncomingVehicle& v : traffic.vehicles()) {
    if (v.spawn_time > 0.0 || v.s > s.intersection.approach_length_m) continue;
    for (const sim::VehicleSample& m : log.vehicles) {
      if (m.id != v.id || m.t > 0.0) continue;
      ++at_start;
      const VehicleState turnlab = traffic.StateOf(v, 0.0);
      EXPECT_NEAR(m.state.position.x, turnlab.position.x, 0.01) << v.id;
      EXPECT_NEAR(m.state.position.y, turnlab.position.y, 0.01) << v.id;
      EXPECT_NEAR(m.s, v.s, 0.01) << v.id;
      EXPECT_NEAR(m.state.speed, v.speed, 0.01) << v.id;
    }
  }
  EXPECT_GE(at_start, 2);
  // and SUMO inserted every vehicle of turnlab's population that entered before the ego's exit
  for (const world::OncomingVehicle& v : traffic.vehicles()) {
    if (v.spawn_time > log.end_time - 5.0) continue;
    bool found = false;
    for (const sim::DriverOutcome& d : log.drivers) found = found || d.id == v.id;
    EXPECT_TRUE(found) << "vehicle " << v.id << " arriving at " << v.spawn_time;
  }
  // scored by turnlab's metrics
  const eval::RunMetrics m = eval::ComputeMetrics(log);
  EXPECT_EQ(m.crossed, 1);
  EXPECT_FALSE(m.jerk_samples.empty());
  fs::remove_all(dir);
}

TEST(SumoPeer, RunEndsAtTheExitLineOrAfterTheRunOutWithTurnlabsSignalMetrics) {
  sim::Scenario s = Small(true);
  const fs::path dir = TempDir("runout");
  const sim::RunLog at_d = RunSumoPeer(s, {}, dir);
  ASSERT_EQ(at_d.status, sim::RunStatus::kCompleted) << at_d.message;
  EXPECT_DOUBLE_EQ(at_d.end_time, at_d.travel_time);  // as turnlab run: the run ends at D
  EXPECT_DOUBLE_EQ(at_d.ego.back().state.t, at_d.end_time);
  s.intersection.exit_length_m = 70.0;
  s.simulation.run_out_m = 55.0;
  const sim::RunLog far = RunSumoPeer(s, {}, dir);
  ASSERT_EQ(far.status, sim::RunStatus::kCompleted) << far.message;
  const eval::RunMetrics m = eval::ComputeMetrics(far);
  EXPECT_GT(m.travel_time_far_s, m.travel_time_s + 2.0);
  EXPECT_LE(m.travel_time_far_s, far.end_time + 1e-9);
  const world::SignalPhase phase = s.signal.StateAt(m.first_zone_t).phase;
  EXPECT_EQ(m.turn_phase, world::PhaseName(phase));
  fs::remove_all(dir);
}

TEST(SumoPeer, DoublingHorizonsGiveTheLogOfOneRunToTheEnd) {
  sim::Scenario s = Small(true);
  s.signal.offset_s = 20.0;  // the ego waits for the next green: past the first horizon
  s.duration_s = 90.0;
  const fs::path dir = TempDir("horizon");
  SumoOptions once;
  once.first_horizon_s = s.duration_s;
  SumoOptions doubling;
  doubling.first_horizon_s = 1.0;
  const sim::RunLog a = RunSumoPeer(s, once, dir), b = RunSumoPeer(s, doubling, dir);
  ASSERT_EQ(a.status, sim::RunStatus::kCompleted) << a.message;
  EXPECT_GT(a.end_time, 1.0 + s.signal.cycle_s);
  EXPECT_EQ(logs::EgoCsv(a), logs::EgoCsv(b));
  EXPECT_EQ(logs::TracksCsv(a), logs::TracksCsv(b));
  fs::remove_all(dir);
}

TEST(SumoPeer, SsmPetIsTheLeastMeasuredOneAndNotAMissingOne) {
  const std::string xml =
      "<SSMLog><conflict ego=\"ego\" foe=\"1\"><PET time=\"NA\" value=\"NA\"/></conflict>"
      "<conflict ego=\"ego\" foe=\"2\"><PET time=\"3\" value=\"2.50\"/></conflict>"
      "<conflict ego=\"ego\" foe=\"3\"><PET time=\"4\" value=\"1.75\"/></conflict></SSMLog>";
  EXPECT_DOUBLE_EQ(SsmMinPet(xml, "ssm.xml"), 1.75);
  EXPECT_TRUE(std::isnan(SsmMinPet("<SSMLog/>", "ssm.xml")));
  EXPECT_THROW(SsmMinPet("<SSMLog>", "ssm.xml"), RunError);
}

TEST(SumoPeer, SameScenarioGivesByteIdenticalLogs) {
  const sim::Scenario s = Small(true);
  const fs::path a = TempDir("a"), b = TempDir("b");
  const sim::RunLog first = RunSumoPeer(s, {}, a), second = RunSumoPeer(s, {}, b);
  EXPECT_EQ(logs::EgoCsv(first), logs::EgoCsv(second));
  EXPECT_EQ(logs::TracksCsv(first), logs::TracksCsv(second));
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(SumoPeer, MissingSumoIsBadInputSayingWhatToInstall) {
  SumoOptions o;
  o.sumo = "/nonexistent/sumo";
  try {
    RunSumoPeer(Small(false), o, TempDir("missing"));
    FAIL() << "ran";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("--sumo /nonexistent/sumo"), std::string::npos) << what;
    EXPECT_NE(what.find("install Debian's package sumo"), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(TempDir("missing")));
}

TEST(SumoPeer, FailingSumoIsARunErrorWithItsOutputTail) {
  SumoOptions o;
  o.sumo = "/bin/false";
  const fs::path dir = TempDir("false");
  EXPECT_THROW(RunSumoPeer(Small(false), o, dir), RunError);
  EXPECT_TRUE(fs::exists(dir / "net.net.xml"));  // what was written stays
  fs::remove_all(dir);
}

}  // namespace
}  // namespace turnlab::peer
