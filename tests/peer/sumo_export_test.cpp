#include "peer/sumo_export.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <pugixml.hpp>
#include <string>

#include "sim/scenario_loader.h"
#include "sim/simulation.h"
#include "world/traffic.h"

namespace turnlab::peer {
namespace {

sim::Scenario Flow(double vph, bool signal) {
  sim::Scenario s;
  s.name = "peer";
  s.source = "peer.yaml";
  s.seed = 7;
  s.duration_s = 90.0;
  s.traffic.flow_rate_vph = vph;
  s.signal.enabled = signal;
  s.signal.offset_s = 12.0;
  return s;
}

const SumoDeparture& Find(const std::vector<SumoDeparture>& all, const std::string& id) {
  for (const auto& d : all) {
    if (d.id == id) return d;
  }
  throw std::runtime_error("no departure " + id);
}

// every oncoming vehicle of turnlab's run, read back from the written routes file
void ExpectRoutesCarryTurnlabsPopulation(const sim::Scenario& s) {
  const SumoExport e = ExportScenario(s);
  const auto parsed = ParseRoutes(e.routes, "routes.rou.xml", s.intersection);
  const world::Intersection x = sim::MakeIntersection(s);
  const world::Traffic traffic = sim::MakeTraffic(s, x);
  ASSERT_EQ(parsed.size(), traffic.vehicles().size() + 1);  // and the ego
  const double approach = s.intersection.approach_length_m;
  for (const world::OncomingVehicle& v : traffic.vehicles()) {
    const SumoDeparture& d = Find(parsed, std::to_string(v.id));
    EXPECT_EQ(d.lane, v.lane) << v.id;
    const bool on_road = v.active || v.s > 0.0;
    EXPECT_EQ(d.on_road, on_road) << v.id;
    EXPECT_EQ(d.depart_s, on_road ? 0.0 : std::max(v.spawn_time, 0.0)) << v.id;
    EXPECT_EQ(d.speed_mps, v.speed) << v.id;
    EXPECT_EQ(d.max_speed_mps, v.desired_speed) << v.id;
    EXPECT_EQ(d.length_m, v.box.length) << v.id;
    EXPECT_EQ(d.width_m, v.box.width) << v.id;
    if (v.s <= approach) {
      EXPECT_EQ(d.edge, "N_in") << v.id;
      EXPECT_EQ(d.pos_m, v.s) << v.id;
    } else {  // past the stop line at t = 0: on the exit edge, front at least a length in
      EXPECT_EQ(d.edge, "S_out") << v.id;
      EXPECT_GE(d.pos_m, v.box.length) << v.id;
    }
  }
  const SumoDeparture& ego = Find(parsed, "ego");
  EXPECT_EQ(ego.edge, "S_in");
  EXPECT_EQ(ego.lane, s.intersection.ego_lane);
  EXPECT_EQ(ego.depart_s, 0.0);
  EXPECT_EQ(ego.pos_m, approach - s.ego.distance_to_stop_line_m);
  EXPECT_EQ(ego.speed_mps, s.ego.speed_mps);
}

TEST(SumoExport, RoutesRoundTripTurnlabsPrefilledFlow) {
  ExpectRoutesCarryTurnlabsPopulation(Flow(1400.0, false));
}

TEST(SumoExport, RoutesRoundTripTheRoadAfterTheSignalsWarmUp) {
  const sim::Scenario s = Flow(1400.0, true);
  ExpectRoutesCarryTurnlabsPopulation(s);
  // the warm-up leaves a queue standing at the red: inserted standing where turnlab has it
  const world::Intersection x = sim::MakeIntersection(s);
  const world::Traffic traffic = sim::MakeTraffic(s, x);
  int standing = 0;
  for (const auto& v : traffic.vehicles()) standing += v.active && v.speed == 0.0 ? 1 : 0;
  EXPECT_GT(standing, 0);
}

TEST(SumoExport, RoutesRoundTripListedVehiclesAndTheFlowBehindThem) {
  sim::Scenario s = Flow(600.0, false);
  s.traffic.vehicles = {{0, 40.0, 12.0}, {2, 80.0, 13.0}};
  ExpectRoutesCarryTurnlabsPopulation(s);
  const auto parsed = ParseRoutes(ExportScenario(s).routes, "r", s.intersection);
  int arrivals = 0;
  for (const auto& d : parsed) arrivals += d.depart_s > 0.0 ? 1 : 0;
  EXPECT_GT(arrivals, 5);  // the flow enters at the lane start from t = 0 on
}

TEST(SumoExport, SameSeedGivesTheSameFilesAndAnotherSeedOthers) {
  sim::Scenario s = Flow(1000.0, true);
  EXPECT_EQ(ExportScenario(s).routes, ExportScenario(s).routes);
  const std::string first = ExportScenario(s).routes;
  s.seed = 8;
  EXPECT_NE(ExportScenario(s).routes, first);
}

pugi::xml_node Child(const pugi::xml_document& doc, const char* root, const char* element,
                     const char* id) {
  return doc.child(root).find_child_by_attribute(element, "id", id);
}

TEST(SumoExport, EdgesCarryLaneCountsWidthsMedianAndStopLines) {
  sim::Scenario s = Flow(600.0, false);
  s.intersection.lane_width_m = 3.2;
  s.intersection.median_width_m = 4.0;
  s.intersection.approach_lanes = 2;
  s.intersection.exit_lanes = 3;
  s.intersection.oncoming_lanes = 2;
  s.intersection.approach_length_m = 120.0;
  s.intersection.exit_length_m = 60.0;
  const world::Intersection x = sim::MakeIntersection(s);
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_string(ExportScenario(s).edges.c_str()));
  const pugi::xml_node n_in = Child(doc, "edges", "edge", "N_in");
  EXPECT_EQ(n_in.attribute("numLanes").as_int(), 2);
  EXPECT_DOUBLE_EQ(n_in.attribute("width").as_double(), 3.2);
  // median side at x = -2, from the leg's start to the stop line
  const double l = x.stop_line_distance();
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  ASSERT_EQ(std::sscanf(n_in.attribute("shape").as_string(), "%lf,%lf %lf,%lf", &x0, &y0, &x1, &y1),
            4);
  EXPECT_NEAR(x0, -2.0, 1e-12);
  EXPECT_NEAR(x1, -2.0, 1e-12);
  EXPECT_NEAR(y0, l + 120.0, 1e-12);
  EXPECT_NEAR(y1, l, 1e-12);
  const pugi::xml_node w_out = Child(doc, "edges", "edge", "W_out");
  EXPECT_EQ(w_out.attribute("numLanes").as_int(), 3);
  EXPECT_GT(Child(doc, "edges", "edge", "N_in").attribute("priority").as_int(),
            Child(doc, "edges", "edge", "E_in").attribute("priority").as_int());
}

TEST(SumoExport, SignalIsTheFixedTimePlanWithAPermittedLeftTurn) {
  const sim::Scenario s = Flow(600.0, true);
  const SumoExport e = ExportScenario(s);
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_string(e.tls.c_str()));
  const pugi::xml_node logic = doc.child("tlLogics").child("tlLogic");
  EXPECT_DOUBLE_EQ(logic.attribute("offset").as_double(), 12.0);
  int left = -1;
  std::vector<int> oncoming;
  for (const pugi::xml_node c : doc.child("tlLogics").children("connection")) {
    const std::string from = c.attribute("from").as_string(), to = c.attribute("to").as_string();
    if (from == "S_in" && to == "W_out") left = c.attribute("linkIndex").as_int();
    if (from == "N_in") oncoming.push_back(c.attribute("linkIndex").as_int());
  }
  ASSERT_GE(left, 0);
  ASSERT_EQ(oncoming.size(), 3u);
  std::vector<std::pair<double, std::string>> phases;
  double cycle = 0.0;
  for (const pugi::xml_node p : logic.children("phase")) {
    phases.emplace_back(p.attribute("duration").as_double(), p.attribute("state").as_string());
    cycle += phases.back().first;
  }
  EXPECT_DOUBLE_EQ(cycle, s.signal.cycle_s);
  ASSERT_GE(phases.size(), 4u);
  EXPECT_DOUBLE_EQ(phases[0].first, s.signal.green_s);
  EXPECT_EQ(phases[0].second[static_cast<std::size_t>(left)], 'g');  // yields to the oncoming
  for (const int k : oncoming) EXPECT_EQ(phases[0].second[static_cast<std::size_t>(k)], 'G');
  EXPECT_DOUBLE_EQ(phases[1].first, s.signal.yellow_s);
  EXPECT_EQ(phases[1].second[static_cast<std::size_t>(left)], 'y');
  EXPECT_DOUBLE_EQ(phases[2].first, s.signal.all_red_s);
  EXPECT_EQ(phases[2].second.find_first_not_of('r'), std::string::npos);
  EXPECT_EQ(phases[3].second[static_cast<std::size_t>(left)], 'r');
}

TEST(SumoExport, WithoutSignalTheJunctionGivesTheNorthSouthRoadPriority) {
  const SumoExport e = ExportScenario(Flow(600.0, false));
  EXPECT_TRUE(e.tls.empty());
  EXPECT_NE(e.nodes.find("id=\"C\" x=\"0\" y=\"0\" type=\"priority\""), std::string::npos);
}

TEST(SumoExport, ListedVehicleInsideTheBoxIsRefusedNamingItsField) {
  sim::Scenario s = Flow(0.0, false);
  s.traffic.vehicles = {{0, 30.0, 12.0}, {1, -3.0, 12.0}};
  try {
    ExportScenario(s);
    FAIL() << "exported";
  } catch (const sim::ScenarioError& e) {
    EXPECT_EQ(e.field(), "traffic.vehicles[1].distance_to_stop_line_m");
    EXPECT_NE(std::string(e.what()).find("peer.yaml"), std::string::npos) << e.what();
  }
}

TEST(SumoExport, FewerExitLanesThanOncomingLanesIsRefused) {
  sim::Scenario s = Flow(600.0, false);
  s.intersection.exit_lanes = 2;
  try {
    ExportScenario(s);
    FAIL() << "exported";
  } catch (const sim::ScenarioError& e) {
    EXPECT_EQ(e.field(), "intersection.exit_lanes");
  }
}

}  // namespace
}  // namespace turnlab::peer
