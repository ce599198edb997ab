#include "peer/sumo_export.h"

#include <algorithm>
#include <cmath>
#include <pugixml.hpp>

#include "common/error.h"
#include "common/format.h"
#include "sim/scenario_loader.h"
#include "sim/simulation.h"
#include "world/traffic.h"

namespace turnlab::peer {
namespace {

// SUMO's edge speed limit [m/s]: above every desired speed, so each vehicle's vType maxSpeed
// (its IDM v0) and the turn's curvature limit its speed, as in turnlab
constexpr double kEdgeSpeed = 60.0;

std::string Num(double x) { return FormatExact(x); }

std::string Point(double x, double y) { return Num(x) + "," + Num(y); }

// A problem SUMO cannot represent, at the scenario's field.
[[noreturn]] void Unexportable(const sim::Scenario& s, const std::string& field,
                               const std::string& value, const std::string& why) {
  throw sim::ScenarioError({{s.source.empty() ? s.name : s.source, 0, field, value,
                             "SUMO cannot represent this: " + why}});
}

void CheckExportable(const sim::Scenario& s) {
  const auto& p = s.intersection;
  if (p.exit_lanes < p.oncoming_lanes) {
    Unexportable(s, "intersection.exit_lanes", std::to_string(p.exit_lanes),
                 "every oncoming lane needs a straight exit lane in SUMO (expected at least "
                 "intersection.oncoming_lanes = " +
                     std::to_string(p.oncoming_lanes) + ")");
  }
  const double exit_edge = p.exit_length_m - p.crosswalk_width_m - p.stop_line_gap_m;
  if (exit_edge < s.ego.vehicle.length_m) {
    Unexportable(s, "intersection.exit_length_m", Num(p.exit_length_m),
                 "the exit edge beyond the west stop-line distance would be " + Num(exit_edge) +
                     " m, shorter than the ego (expected exit_length_m >= crosswalk_width_m + "
                     "stop_line_gap_m + ego.vehicle.length_m)");
  }
  for (std::size_t i = 0; i < s.traffic.vehicles.size(); ++i) {
    const double d = s.traffic.vehicles[i].distance_to_stop_line_m;
    if (d < 0.0) {
      Unexportable(s, "traffic.vehicles[" + std::to_string(i) + "].distance_to_stop_line_m", Num(d),
                   "SUMO inserts vehicles on edges only, not inside the junction (expected "
                   "a vehicle at or before its stop line)");
    }
  }
}

// The plain-XML edges of the four legs. Each edge's shape is the median-side border of its
// lanes (lanes spread to the right of it), ending at the stop line: netconvert keeps the shapes,
// so the junction spans stop line to stop line.
struct Leg {
  const char* id;
  const char* from;
  const char* to;
  int lanes;
  int priority;
  double x0, y0, x1, y1;
};

std::vector<Leg> Legs(const sim::Scenario& s, const world::Intersection& x) {
  const auto& p = s.intersection;
  const double m = p.median_width_m / 2.0, l = x.stop_line_distance();
  const double far = l + p.approach_length_m;
  const double west = x.box_half() + p.exit_length_m;  // end of the ego's exit leg
  const int in = p.approach_lanes, out = p.exit_lanes;
  return {
      {"S_in", "S", "C", in, 2, m, -far, m, -l},    {"N_out", "C", "N", out, 2, m, l, m, far},
      {"N_in", "N", "C", in, 2, -m, far, -m, l},    {"S_out", "C", "S", out, 2, -m, -l, -m, -far},
      {"W_out", "C", "W", out, 1, -l, m, -west, m}, {"W_in", "W", "C", in, 1, -west, -m, -l, -m},
      {"E_in", "E", "C", in, 1, far, m, l, m},      {"E_out", "C", "E", out, 1, l, -m, far, -m}};
}

struct Link {
  std::string from, to;
  int from_lane = 0, to_lane = 0;  // SUMO indices
  char green = 'G';                // 'G' priority, 'g' permitted (yields)
  bool ns = true;                  // served by phase A (the north-south road)
};

// Every connection, in the signal's link order: each approach's lanes straight on (an extra
// approach lane joins the outermost exit lane), and the ego's left turn from its lane.
std::vector<Link> Links(const sim::Scenario& s) {
  const auto& p = s.intersection;
  const int in = p.approach_lanes, out = p.exit_lanes;
  std::vector<Link> links;
  const auto straight = [&](const char* from, const char* to, bool ns) {
    for (int k = 0; k < in; ++k) {
      links.push_back({from, to, SumoLane(k, in), SumoLane(std::min(k, out - 1), out), 'G', ns});
    }
  };
  straight("N_in", "S_out", true);
  straight("S_in", "N_out", true);
  links.push_back(
      {"S_in", "W_out", SumoLane(p.ego_lane, in), SumoLane(p.exit_lane, out), 'g', true});
  straight("E_in", "W_out", false);
  straight("W_in", "E_out", false);
  return links;
}

std::string NodesXml(const sim::Scenario& s, const std::vector<Leg>& legs) {
  std::string out = "<nodes>\n";
  out += s.signal.enabled ? "  <node id=\"C\" x=\"0\" y=\"0\" type=\"traffic_light\" tl=\"C\"/>\n"
                          : "  <node id=\"C\" x=\"0\" y=\"0\" type=\"priority\"/>\n";
  for (const Leg& g : legs) {
    if (std::string(g.from) == "C") {
      out += "  <node id=\"" + std::string(g.to) + "\" x=\"" + Num(g.x1) + "\" y=\"" + Num(g.y1) +
             "\" type=\"dead_end\"/>\n";
    }
  }
  return out + "</nodes>\n";
}

std::string EdgesXml(const sim::Scenario& s, const std::vector<Leg>& legs) {
  std::string out = "<edges>\n";
  for (const Leg& g : legs) {
    out += "  <edge id=\"" + std::string(g.id) + "\" from=\"" + g.from + "\" to=\"" + g.to +
           "\" numLanes=\"" + std::to_string(g.lanes) + "\" width=\"" +
           Num(s.intersection.lane_width_m) + "\" speed=\"" + Num(kEdgeSpeed) + "\" priority=\"" +
           std::to_string(g.priority) + "\" shape=\"" + Point(g.x0, g.y0) + " " +
           Point(g.x1, g.y1) + "\"/>\n";
  }
  return out + "</edges>\n";
}

std::string ConnectionXml(const Link& k) {
  return "from=\"" + k.from + "\" to=\"" + k.to + "\" fromLane=\"" + std::to_string(k.from_lane) +
         "\" toLane=\"" + std::to_string(k.to_lane) + "\"";
}

std::string ConnectionsXml(const std::vector<Link>& links) {
  std::string out = "<connections>\n";
  for (const Link& k : links) out += "  <connection " + ConnectionXml(k) + "/>\n";
  return out + "</connections>\n";
}

// The fixed-time plan of world/signal.h: phase A green (the left turn permitted, 'g'), yellow,
// all red, then phase B for the rest of the cycle with the same yellow and all red when they fit.
std::string TlsXml(const world::SignalPlan& plan, const std::vector<Link>& links) {
  const auto state = [&](char ns, char ew) {
    std::string st;
    for (const Link& k : links) st += k.ns ? (ns == 'G' ? k.green : ns) : ew;
    return st;
  };
  const double rest = plan.cycle_s - plan.green_s - plan.yellow_s - plan.all_red_s;
  const bool b_clears = rest - plan.yellow_s - plan.all_red_s >= 1.0;
  const double b_green = b_clears ? rest - plan.yellow_s - plan.all_red_s : rest;
  const std::pair<double, std::string> phases[] = {
      {plan.green_s, state('G', 'r')},
      {plan.yellow_s, state('y', 'r')},
      {plan.all_red_s, state('r', 'r')},
      {b_green, state('r', 'G')},
      {b_clears ? plan.yellow_s : 0.0, state('r', 'y')},
      {b_clears ? plan.all_red_s : 0.0, state('r', 'r')}};
  std::string out =
      "<tlLogics>\n  <tlLogic id=\"C\" type=\"static\" programID=\"turnlab\" offset=\"" +
      Num(plan.offset_s) + "\">\n";
  for (const auto& [duration, st] : phases) {
    if (duration > 0.0) {
      out += "    <phase duration=\"" + Num(duration) + "\" state=\"" + st + "\"/>\n";
    }
  }
  out += "  </tlLogic>\n";
  for (std::size_t i = 0; i < links.size(); ++i) {
    out += "  <connection " + ConnectionXml(links[i]) + " tl=\"C\" linkIndex=\"" +
           std::to_string(i) + "\"/>\n";
  }
  return out + "</tlLogics>\n";
}

// A vType per vehicle: turnlab's IDM (traffic.idm) with the vehicle's own v0 and size, no
// speed deviation and no lane changes (turnlab's vehicles keep their lanes).
std::string VTypeXml(const std::string& id, const world::IdmParams& idm, double v0, double length,
                     double width) {
  return "  <vType id=\"" + id + "\" carFollowModel=\"IDM\" accel=\"" + Num(idm.max_accel_mps2) +
         "\" decel=\"" + Num(idm.comfort_decel_mps2) + "\" emergencyDecel=\"" +
         Num(idm.max_decel_mps2) + "\" tau=\"" + Num(idm.time_headway_s) + "\" minGap=\"" +
         Num(idm.min_gap_m) + "\" delta=\"" + Num(idm.exponent) + "\" maxSpeed=\"" + Num(v0) +
         "\" length=\"" + Num(length) + "\" width=\"" + Num(width) +
         "\" speedDev=\"0\" sigma=\"0\" lcStrategic=\"-1\" lcCooperative=\"0\" lcSpeedGain=\"0\" "
         "lcKeepRight=\"0\"/>\n";
}

// The oncoming population of turnlab's run (same seed, same draws) as departures: a vehicle on
// the road at t = 0 where turnlab puts it (one already past the box on the exit edge), a flow
// arrival at the lane start at its arrival time.
std::vector<SumoDeparture> Departures(const sim::Scenario& s, const world::Intersection& x) {
  const world::Traffic traffic = sim::MakeTraffic(s, x);
  const double approach = s.intersection.approach_length_m;
  const double box = 2.0 * x.stop_line_distance();  // the junction, stop line to stop line
  std::vector<SumoDeparture> out;
  const auto& e = s.ego.vehicle;
  out.push_back({"ego", "S_in", s.intersection.ego_lane, 0.0,
                 approach - s.ego.distance_to_stop_line_m, s.ego.speed_mps,
                 s.traffic.idm.desired_speed_mps, e.length_m, e.width_m, true});
  for (const world::OncomingVehicle& v : traffic.vehicles()) {
    // on the road at t = 0 (prefilled, listed, or entered during a signal's warm-up), or
    // arriving at the lane start (at its time, or at once when it waited for room before t = 0)
    SumoDeparture d;
    d.id = std::to_string(v.id);
    d.edge = "N_in";
    d.lane = v.lane;
    d.on_road = v.active || v.s > 0.0;
    d.depart_s = d.on_road ? 0.0 : std::max(v.spawn_time, 0.0);
    d.pos_m = v.s;
    d.speed_mps = v.speed;
    d.max_speed_mps = v.desired_speed;
    d.length_m = v.box.length;
    d.width_m = v.box.width;
    if (v.s > approach) {  // in or past the box at t = 0: from the exit edge's start on
      d.edge = "S_out";
      d.pos_m = std::clamp(v.s - approach - box, v.box.length, approach);
    }
    out.push_back(d);
  }
  return out;
}

std::string RoutesXml(const sim::Scenario& s, const std::vector<SumoDeparture>& departures) {
  std::string out = "<routes>\n";
  for (const SumoDeparture& d : departures) {
    out += VTypeXml("t_" + d.id, s.traffic.idm, d.max_speed_mps, d.length_m, d.width_m);
  }
  out += "  <route id=\"ego_turn\" edges=\"S_in W_out\"/>\n";
  out += "  <route id=\"oncoming\" edges=\"N_in S_out\"/>\n";
  out += "  <route id=\"oncoming_past\" edges=\"S_out\"/>\n";
  // SUMO reads departures in time order
  std::vector<const SumoDeparture*> order;
  for (const SumoDeparture& d : departures) order.push_back(&d);
  std::stable_sort(order.begin(), order.end(),
                   [](const auto* a, const auto* b) { return a->depart_s < b->depart_s; });
  const int in = s.intersection.approach_lanes, exits = s.intersection.exit_lanes;
  for (const SumoDeparture* d : order) {
    const bool ego = d->id == "ego";
    const std::string route = ego ? "ego_turn" : d->edge == "N_in" ? "oncoming" : "oncoming_past";
    const int lanes = d->edge == "S_out" ? exits : in;
    out += "  <vehicle id=\"" + d->id + "\" type=\"t_" + d->id + "\" route=\"" + route +
           "\" depart=\"" + Num(d->depart_s) + "\" departLane=\"" +
           std::to_string(SumoLane(d->lane, lanes)) + "\" departPos=\"" + Num(d->pos_m) +
           "\" departSpeed=\"" + Num(d->speed_mps) + "\"";
    // on the road at t = 0: inserted as turnlab has it, without SUMO's checks; an arrival
    // waits for a safe gap to its leader at the lane start, as in turnlab, but without SUMO's
    // look-ahead speed checks, which discard (not delay) a vehicle at its desired speed
    out += d->on_road ? " insertionChecks=\"none\""
                      : " insertionChecks=\"collision leaderGap followerGap\"";
    out += "/>\n";
  }
  return out + "</routes>\n";
}

}  // namespace

SumoExport ExportScenario(const sim::Scenario& scenario) {
  CheckExportable(scenario);
  const world::Intersection x = sim::MakeIntersection(scenario);
  const std::vector<Leg> legs = Legs(scenario, x);
  const std::vector<Link> links = Links(scenario);
  SumoExport out;
  out.nodes = NodesXml(scenario, legs);
  out.edges = EdgesXml(scenario, legs);
  out.connections = ConnectionsXml(links);
  if (scenario.signal.enabled) {
    out.tls = TlsXml(scenario.signal, links);
    out.additional =
        "<additional>\n  <timedEvent type=\"SaveTLSSwitchStates\" source=\"C\" "
        "dest=\"signal_states.xml\"/>\n</additional>\n";
  }
  out.departures = Departures(scenario, x);
  out.routes = RoutesXml(scenario, out.departures);
  return out;
}

std::vector<SumoDeparture> ParseRoutes(std::string_view xml, const std::string& source,
                                       const world::IntersectionParams& intersection) {
  pugi::xml_document doc;
  if (const auto r = doc.load_buffer(xml.data(), xml.size()); !r) {
    throw InputError(source + ": not XML: " + r.description());
  }
  const pugi::xml_node routes = doc.child("routes");
  if (!routes) throw InputError(source + ": no <routes> element");
  std::vector<SumoDeparture> out;
  for (const pugi::xml_node v : routes.children("vehicle")) {
    const std::string type = v.attribute("type").as_string();
    const pugi::xml_node t = routes.find_child_by_attribute("vType", "id", type.c_str());
    if (!t)
      throw InputError(source + ": vehicle " + v.attribute("id").as_string() + ": no vType " +
                       type);
    const std::string route = v.attribute("route").as_string();
    const pugi::xml_node r = routes.find_child_by_attribute("route", "id", route.c_str());
    if (!r)
      throw InputError(source + ": vehicle " + v.attribute("id").as_string() + ": no route " +
                       route);
    SumoDeparture d;
    d.id = v.attribute("id").as_string();
    const std::string edges = r.attribute("edges").as_string();
    d.edge = edges.substr(0, edges.find(' '));
    const int lanes = d.edge == "S_out" ? intersection.exit_lanes : intersection.approach_lanes;
    d.lane = SumoLane(v.attribute("departLane").as_int(), lanes);
    d.depart_s = v.attribute("depart").as_double();
    d.pos_m = v.attribute("departPos").as_double();
    d.speed_mps = v.attribute("departSpeed").as_double();
    d.max_speed_mps = t.attribute("maxSpeed").as_double();
    d.length_m = t.attribute("length").as_double();
    d.width_m = t.attribute("width").as_double();
    d.on_road = std::string(v.attribute("insertionChecks").as_string()) == "none";
    out.push_back(d);
  }
  return out;
}

}  // namespace turnlab::peer
