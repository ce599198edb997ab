#include "peer/sumo_outputs.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <numbers>
#include <pugixml.hpp>

#include "common/angles.h"
#include "common/error.h"
#include "sim/simulation.h"
#include "vehicles/raycast_vehicle.h"
#include "world/traffic.h"

namespace turnlab::peer {
namespace {

// turnlab's yaw (counter-clockwise from +x) of SUMO's navigational angle [deg].
double YawOf(double angle_deg) {
  return WrapAngle(std::numbers::pi / 2.0 - angle_deg * std::numbers::pi / 180.0);
}

vehicles::Pose3 PlanarPose(const Vec2& p, double z, double yaw) {
  return {p.x, p.y, z, std::cos(yaw / 2.0), 0.0, 0.0, std::sin(yaw / 2.0)};
}

// The ego at one step: rear axle from the front bumper, body and wheel poses on flat ground.
sim::EgoSample EgoSampleAt(double t, const Vec2& front, double yaw, double speed, double accel,
                           const vehicles::VehicleParams& vp) {
  sim::EgoSample e;
  VehicleState& s = e.state;
  s.t = t;
  const Vec2 heading = Heading(yaw), left{-heading.y, heading.x};
  s.position = front - heading * (vp.length_m - vp.rear_overhang_m);
  s.yaw = yaw;
  s.speed = speed;
  s.accel = accel;
  e.chassis = PlanarPose(s.position + heading * vp.center_offset_m(),
                         vehicles::RaycastVehicle::kBodyClearance + vp.height_m / 2.0, yaw);
  const Vec2 front_axle = s.position + heading * vp.wheelbase_m;
  const Vec2 half_track = left * (vp.track_m / 2.0);
  const Vec2 wheels[] = {front_axle + half_track, front_axle - half_track, s.position + half_track,
                         s.position - half_track};
  for (int k = 0; k < 4; ++k) e.wheels[k] = PlanarPose(wheels[k], vp.wheel_radius_m, yaw);
  e.reference.t = t;  // no plan: the reference is the state itself
  e.reference.position = s.position;
  e.reference.yaw = yaw;
  e.reference.speed = speed;
  e.reference.accel = accel;
  return e;
}

// Yaw rate by central differences of the yaw, steer of the equivalent bicycle, path station.
void Differentiate(std::vector<sim::EgoSample>& ego, const world::Intersection& x,
                   double wheelbase) {
  double s_min = -1e300;
  for (std::size_t i = 0; i < ego.size(); ++i) {
    const std::size_t a = i > 0 ? i - 1 : i, b = i + 1 < ego.size() ? i + 1 : i;
    VehicleState& s = ego[i].state;
    const double dt = ego[b].state.t - ego[a].state.t;
    s.yaw_rate = dt > 0.0 ? WrapAngle(ego[b].state.yaw - ego[a].state.yaw) / dt : 0.0;
    s.steer = s.speed > 0.1 ? std::atan(wheelbase * s.yaw_rate / s.speed) : 0.0;
    ego[i].path_s = x.nominal_path().Project(s.position, s_min).s;
    s_min = ego[i].path_s - 1.0;
    ego[i].reference.s = ego[i].path_s;
  }
}

pugi::xml_document Parse(std::string_view xml, const std::string& source) {
  pugi::xml_document doc;
  if (const auto r = doc.load_buffer(xml.data(), xml.size()); !r) {
    throw RunError(source + ": not XML (" + r.description() + " at byte " +
                   std::to_string(r.offset) + ")");
  }
  return doc;
}

// The collisions of the ego in SUMO's collision output, where the ego was at each.
std::vector<sim::CollisionRecord> EgoCollisions(std::string_view xml,
                                                const std::vector<sim::EgoSample>& ego) {
  std::vector<sim::CollisionRecord> out;
  const pugi::xml_document collisions = Parse(xml, "collisions.xml");
  for (const pugi::xml_node c : collisions.child("collisions").children("collision")) {
    const std::string collider = c.attribute("collider").as_string();
    const std::string victim = c.attribute("victim").as_string();
    if (collider != "ego" && victim != "ego") continue;
    const bool ego_first = collider == "ego";
    sim::CollisionRecord r;
    r.t = c.attribute("time").as_double();
    r.vehicle_id = std::atoi((ego_first ? victim : collider).c_str());
    r.ego_speed = c.attribute(ego_first ? "colliderSpeed" : "victimSpeed").as_double();
    r.vehicle_speed = c.attribute(ego_first ? "victimSpeed" : "colliderSpeed").as_double();
    for (const sim::EgoSample& e : ego) {
      if (e.state.t >= r.t - 1e-9) {
        r.point = e.state.position;
        break;
      }
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace

sim::RunLog ReadSumoRun(const sim::Scenario& scenario, std::string_view fcd_xml,
                        std::string_view collisions_xml, const std::string& fcd_source) {
  sim::RunLog log;
  log.scenario = scenario;
  log.planner = std::string(kSumoPeerName);
  const world::Intersection x = sim::MakeIntersection(scenario);
  const world::Traffic traffic = sim::MakeTraffic(scenario, x);
  const auto& population = traffic.vehicles();
  const auto& vp = scenario.ego.vehicle;
  const double record_dt = scenario.simulation.record_dt_s;
  const Vec2 d = x.destination();

  // every step: the ego, and the oncoming vehicles at the recording instants
  const pugi::xml_document fcd = Parse(fcd_xml, fcd_source);
  std::map<int, sim::DriverOutcome> drivers;
  for (const pugi::xml_node step : fcd.child("fcd-export").children("timestep")) {
    const double t = step.attribute("time").as_double();
    const double k = std::round(t / record_dt);
    const bool record = std::abs(t - k * record_dt) < 1e-6;
    if (record) log.record_times.push_back(k * record_dt);
    for (const pugi::xml_node v : step.children("vehicle")) {
      const std::string id = v.attribute("id").as_string();
      const Vec2 front{v.attribute("x").as_double(), v.attribute("y").as_double()};
      const double yaw = YawOf(v.attribute("angle").as_double());
      const double speed = v.attribute("speed").as_double();
      const double accel = v.attribute("acceleration").as_double();
      if (id == "ego") {
        log.ego.push_back(EgoSampleAt(t, front, yaw, speed, accel, vp));
        const Vec2 rear = log.ego.back().state.position;
        if (log.travel_time < 0.0 && rear.x <= d.x && rear.y > 0.0) log.travel_time = t;
        continue;
      }
      const int vid = std::stoi(id);
      if (vid < 1 || vid > static_cast<int>(population.size())) {
        throw RunError(fcd_source + ": vehicle " + id + " is not one of the exported vehicles");
      }
      const world::OncomingVehicle& o = population[static_cast<std::size_t>(vid - 1)];
      if (!drivers.contains(vid)) {
        drivers[vid] = {vid, o.lane, t, o.traits, world::Decision::kNone, -1.0, false};
      }
      if (!record) continue;
      const world::OncomingLane& lane = x.oncoming_lanes()[static_cast<std::size_t>(o.lane)];
      sim::VehicleSample s;
      s.t = k * record_dt;
      s.id = vid;
      s.lane = o.lane;
      s.s = lane.StationOf(front);
      s.state.t = s.t;
      s.state.position = front - Heading(yaw) * (o.box.length / 2.0);
      s.state.yaw = yaw;
      s.state.speed = speed;
      s.state.accel = accel;
      s.box = o.box;
      log.vehicles.push_back(s);
    }
  }
  if (log.ego.empty()) throw RunError(fcd_source + ": SUMO never inserted the ego");
  Differentiate(log.ego, x, vp.wheelbase_m);
  log.end_time = log.ego.back().state.t;
  log.collisions = EgoCollisions(collisions_xml, log.ego);

  // the run ends where turnlab's would: at D, or simulation.run_out_m past it, or at the first
  // collision (SUMO drives on: its collisions are only reported)
  const double run_out = scenario.simulation.run_out_m;
  bool finished = false;
  for (const sim::EgoSample& e : log.ego) {
    finished = run_out > 0.0 ? e.path_s >= x.exit_line_s() + run_out
                             : log.travel_time >= 0.0 && e.state.t >= log.travel_time;
    if (finished) {
      log.end_time = e.state.t;
      break;
    }
  }
  if (!log.collisions.empty()) log.end_time = std::min(log.end_time, log.collisions.front().t);
  std::erase_if(log.collisions,
                [&](const sim::CollisionRecord& c) { return c.t > log.end_time + 1e-9; });
  std::erase_if(log.ego, [&](const sim::EgoSample& e) { return e.state.t > log.end_time + 1e-9; });
  if (log.travel_time > log.end_time) log.travel_time = -1.0;
  while (!log.record_times.empty() && log.record_times.back() > log.end_time + 1e-9) {
    log.record_times.pop_back();
  }
  std::erase_if(log.vehicles,
                [&](const sim::VehicleSample& s) { return s.t > log.end_time + 1e-9; });
  for (const auto& [id, outcome] : drivers) {
    if (outcome.spawn_time <= log.end_time + 1e-9) log.drivers.push_back(outcome);
  }

  if (!log.collisions.empty()) {
    log.status = sim::RunStatus::kCollision;
    log.message = "SUMO reported a collision of the ego with vehicle " +
                  std::to_string(log.collisions.front().vehicle_id);
  } else if (finished) {
    log.status = sim::RunStatus::kCompleted;
    log.message = run_out > 0.0 ? "SUMO's left-turner crossed the exit line and ran out"
                                : "SUMO's left-turner crossed the exit line";
  } else if (log.travel_time >= 0.0) {
    log.status = sim::RunStatus::kTimeout;
    log.message = "SUMO's left-turner did not finish its run-out within the simulated time";
  } else {
    log.status = sim::RunStatus::kTimeout;
    log.message = "SUMO's left-turner did not cross within the simulated time";
  }
  return log;
}

double SsmMinPet(std::string_view ssm_xml, const std::string& source) {
  const pugi::xml_document doc = Parse(ssm_xml, source);
  double least = std::numeric_limits<double>::quiet_NaN();
  for (const pugi::xml_node c : doc.child("SSMLog").children("conflict")) {
    const pugi::xml_node pet = c.child("PET");
    if (!pet) continue;
    const char* text = pet.attribute("value").as_string();  // "NA" when no PET was measured
    char* end = nullptr;
    const double value = std::strtod(text, &end);
    if (end == text || *end != '\0') continue;
    if (std::isfinite(value) && !(value >= least)) least = value;
  }
  return least;
}

}  // namespace turnlab::peer
