#include "logs/outputs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string_view>
#include <utility>

#include "common/atomic_file.h"
#include "common/format.h"
#include "eval/metrics.h"
#include "eval/tracking.h"
#include "sim/scenario_loader.h"

namespace turnlab::logs {
using sim::EgoSample;
using sim::PlanRecord;
using sim::RunLog;
using sim::SaveScenarioYaml;
using sim::VehicleSample;

namespace {

using Json = nlohmann::ordered_json;

// printf-style formatting into a string (the outputs are plain text with fixed precision)
template <typename... Args>
void Append(std::string& out, const char* fmt, Args... args) {
  char buf[512];
  const int n = std::snprintf(buf, sizeof(buf), fmt, args...);
  out.append(buf, static_cast<std::size_t>(std::max(0, std::min(n, 511))));
}

// Writes the fields of a VisitFields struct into a JSON object (scene.json's "intersection").
struct JsonWriter {
  Json& j;
  void operator()(const FieldInfo& f, double& x) { j[std::string(f.name)] = x; }
  void operator()(const FieldInfo& f, int& x) { j[std::string(f.name)] = x; }
  void operator()(const FieldInfo& f, bool& x) { j[std::string(f.name)] = x; }
  void operator()(const FieldInfo& f, std::string& x) { j[std::string(f.name)] = x; }
};

// JSON number or null for non-finite values
Json Num(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

const EgoSample* EgoAt(const RunLog& log, double t) {
  if (log.ego.empty()) return nullptr;
  const auto it = std::lower_bound(log.ego.begin(), log.ego.end(), t - 1e-9,
                                   [](const EgoSample& s, double v) { return s.state.t < v; });
  return it == log.ego.end() ? &log.ego.back() : &*it;
}

}  // namespace

// x with `decimals` decimals, "0.000" rather than "-0.000" for a value that rounds to zero (as
// INTERACTION's files are written).
std::string Decimals(double x, int decimals) {
  std::string text = FormatFixed(x, decimals);
  if (text[0] == '-' && text.find_first_not_of("-0.") == std::string::npos) text.erase(0, 1);
  return text;
}

std::string TrackRow(int id, long frame, long ms, const Vec2& c, const Vec2& v, double yaw,
                     double length, double width) {
  return std::to_string(id) + "," + std::to_string(frame) + "," + std::to_string(ms) + ",car," +
         Decimals(c.x, 3) + "," + Decimals(c.y, 3) + "," + Decimals(v.x, 3) + "," +
         Decimals(v.y, 3) + "," + Decimals(yaw, 4) + "," + Decimals(length, 2) + "," +
         Decimals(width, 2) + "\n";
}

// Rows sorted by track and frame, frames counted from 1 (recording instant k is frame k + 1), the
// oncoming vehicles under their ids, the ego last, one above the largest of them. A run that ends
// between two recording instants (a collision at 20.11 s) records its last state too; its frame
// would repeat the one before (20.1 s), which INTERACTION's frames never do, so it is left out.
std::string TracksCsv(const RunLog& log) {
  const double rec_dt = log.scenario.simulation.record_dt_s;
  const auto& vp = log.scenario.ego.vehicle;
  auto frame = [&](double t) { return std::lround(t / rec_dt) + 1; };
  int ego_id = 1;
  std::vector<const VehicleSample*> rows;
  for (const VehicleSample& m : log.vehicles) {
    rows.push_back(&m);
    ego_id = std::max(ego_id, m.id + 1);
  }
  std::stable_sort(rows.begin(), rows.end(), [](const VehicleSample* a, const VehicleSample* b) {
    return a->id < b->id;  // stable: each track keeps its time order
  });
  std::string out = "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width\n";
  std::pair<int, long> last{-1, 0};  // track and frame of the row before
  for (const VehicleSample* m : rows) {
    if (std::pair<int, long>{m->id, frame(m->t)} == last) continue;
    last = {m->id, frame(m->t)};
    out += TrackRow(m->id, frame(m->t), std::lround(m->t * 1000.0), m->state.position,
                    m->state.velocity(), m->state.yaw, m->box.length, m->box.width);
  }
  for (const double t : log.record_times) {
    if (std::pair<int, long>{ego_id, frame(t)} == last) continue;
    last = {ego_id, frame(t)};
    if (const EgoSample* e = EgoAt(log, t)) {
      const VehicleState& s = e->state;
      out += TrackRow(ego_id, frame(t), std::lround(t * 1000.0),
                      s.position + Heading(s.yaw) * vp.center_offset_m(), s.velocity(), s.yaw,
                      vp.length_m, vp.width_m);
    }
  }
  return out;
}

std::string EgoCsv(const RunLog& log) {
  std::string out =
      "t,x,y,yaw,speed,accel,yaw_rate,steer,cmd_accel,cmd_steer,ref_s,ref_x,ref_y,ref_yaw,"
      "ref_speed,ref_accel,err_lateral,err_heading,err_station,err_speed,path_s";
  const char* names[] = {"chassis", "wheel_fl", "wheel_fr", "wheel_rl", "wheel_rr"};
  for (const char* n : names) {
    for (const char* c : {"x", "y", "z", "qw", "qx", "qy", "qz"}) {
      out += std::string(",") + n + "_" + c;
    }
  }
  out += "\n";
  for (const EgoSample& e : log.ego) {
    const VehicleState& s = e.state;
    Append(out, "%.2f,%.4f,%.4f,%.5f,%.4f,%.4f,%.5f,%.5f,%.4f,%.5f", s.t, s.position.x,
           s.position.y, s.yaw, s.speed, s.accel, s.yaw_rate, s.steer, e.controls.accel,
           e.controls.steer);
    const TrajectoryPoint& r = e.reference;
    Append(out, ",%.4f,%.4f,%.4f,%.5f,%.4f,%.4f,%.4f,%.5f,%.4f,%.4f,%.4f", r.s, r.position.x,
           r.position.y, r.yaw, r.speed, r.accel, e.errors.lateral, e.errors.heading,
           e.errors.station, e.errors.speed, e.path_s);
    const vehicles::Pose3* poses[] = {&e.chassis, &e.wheels[0], &e.wheels[1], &e.wheels[2],
                                      &e.wheels[3]};
    for (const vehicles::Pose3* p : poses) {
      Append(out, ",%.4f,%.4f,%.4f,%.6f,%.6f,%.6f,%.6f", p->x, p->y, p->z, p->qw, p->qx, p->qy,
             p->qz);
    }
    out += "\n";
  }
  return out;
}

std::string DriversCsv(const RunLog& log) {
  std::string out =
      "t,track_id,lane,s,speed,accel,decision,interacting,committed,a_c,t_l,released,"
      "braking_for_ego\n";
  for (const VehicleSample& m : log.vehicles) {
    const auto& mem = m.memory;
    Append(out, "%.2f,%d,%d,%.3f,%.3f,%.3f,%s,%d,%d,%.4f,%.3f,%d,%d\n", m.t, m.id, m.lane, m.s,
           m.state.speed, m.state.accel, std::string(world::ToString(mem.decision)).c_str(),
           mem.interacting ? 1 : 0, mem.committed ? 1 : 0,
           std::isfinite(mem.a_c) ? mem.a_c : -999.0, std::isfinite(mem.t_l) ? mem.t_l : -1.0,
           mem.released ? 1 : 0, mem.braking_for_ego ? 1 : 0);
  }
  return out;
}

std::string PlansJsonl(const RunLog& log) {
  std::string out;
  for (const PlanRecord& p : log.plans) {
    const planner::PlanResult& r = p.result;
    Json j;
    j["t"] = p.t;
    j["decision"] = std::string(planner::ToString(r.decision));
    j["cooperating_vehicle"] = r.cooperating_vehicle;
    j["also_yielding"] = r.also_yielding;
    j["predicted_preempt"] = r.predicted_preempt;
    // the predicted reaction of every vehicle the cycle counted on or gave way to
    Json reactions = Json::object();
    if (r.cooperating_vehicle != 0) reactions[std::to_string(r.cooperating_vehicle)] = "yield";
    for (const int id : r.also_yielding) reactions[std::to_string(id)] = "yield";
    for (const int id : r.predicted_preempt) reactions[std::to_string(id)] = "preempt";
    j["predicted_reactions"] = reactions;
    j["rolling_mismatch"] = r.rolling_mismatch;
    j["solve_time_ms"] = r.solve_time_ms;
    if (!r.step_times.empty()) {  // the ICMP's steps (docs/outputs.md)
      Json steps = Json::object();
      for (const auto& s : r.step_times) steps[std::string(s.step)] = s.ms;
      j["step_ms"] = steps;
    }
    j["message"] = r.message;
    Json candidates = Json::array();
    for (const auto& c : r.candidates) {
      Json cj;
      cj["vehicle"] = c.vehicle_id;
      cj["lane"] = c.lane;
      cj["feasible"] = c.feasible;
      cj["t_p"] = Num(c.t_p);
      cj["t_f"] = Num(c.t_f);
      cj["t_e"] = Num(c.t_e);
      cj["a_c"] = Num(c.a_c);
      Json pts = Json::array();
      for (const Vec2& q : c.conflict_points) pts.push_back({q.x, q.y});
      cj["conflict_points"] = pts;
      cj["reason"] = c.reason;
      candidates.push_back(cj);
    }
    j["candidates"] = candidates;
    // the planned trajectory every 0.2 s: [t, x, y, speed]
    Json traj = Json::array();
    double next = -1e300;
    for (const auto& q : r.trajectory.points) {
      if (q.t + 1e-9 < next) continue;
      traj.push_back({std::round(q.t * 1000.0) / 1000.0, std::round(q.position.x * 1000.0) / 1000.0,
                      std::round(q.position.y * 1000.0) / 1000.0,
                      std::round(q.speed * 1000.0) / 1000.0});
      next = q.t + 0.2;
    }
    j["trajectory"] = traj;
    // both vehicle models' verdicts (simulation.check_drivability; null when not checked)
    auto verdict = [](const planner::DrivabilityReport& d) {
      return Json{{"passed", d.passed},
                  {"failed_pairs", d.failed_pairs},
                  {"worst_score", Num(d.worst.score)},
                  {"worst_position_m", Num(d.worst_position_error_m)},
                  {"worst_heading_rad", Num(d.worst_heading_error_rad)},
                  {"worst_speed_mps", Num(d.worst_speed_error_mps)}};
    };
    j["drivability"] = p.drivability.checked ? Json{{"kinematic", verdict(p.drivability.kinematic)},
                                                    {"bullet", verdict(p.drivability.bullet)}}
                                             : Json(nullptr);
    out += j.dump() + "\n";
  }
  return out;
}

std::string SummaryJson(const RunLog& log) {
  Json j;
  j["scenario"] = log.scenario.name;
  j["source"] = log.scenario.source;
  j["seed"] = log.scenario.seed;
  const eval::TimingStats timing = eval::PlannerTiming(log);
  Json planner;
  planner["name"] = log.planner;
  planner["cycles"] = timing.cycles;
  planner["time_ms"] = {
      {"median", timing.median_ms}, {"p99", timing.p99_ms}, {"max", timing.max_ms}};
  j["planner"] = planner;
  j["status"] = std::string(ToString(log.status));
  j["message"] = log.message;
  j["duration_s"] = log.end_time;
  Json ego;
  ego["crossed"] = log.travel_time >= 0.0;
  ego["travel_time_s"] = log.travel_time >= 0.0 ? Json(log.travel_time) : Json(nullptr);
  double max_speed = 0.0;
  for (const auto& e : log.ego) max_speed = std::max(max_speed, e.state.speed);
  ego["max_speed_mps"] = max_speed;
  // the signal metrics of eval/metrics.h, also under "metrics" (none / null when unscored)
  const Json metrics = Json::parse(eval::MetricsJson(log));  // eval/metrics.h, docs/metrics.md
  ego["turn_phase"] = metrics.value("turn_phase", std::string("none"));
  ego["travel_time_far_s"] = metrics.value("travel_time_far_s", Json(nullptr));
  j["ego"] = ego;
  Json collisions = Json::array();
  for (const auto& c : log.collisions) {
    collisions.push_back({{"t", c.t},
                          {"vehicle", c.vehicle_id},
                          {"x", c.point.x},
                          {"y", c.point.y},
                          {"ego_speed_mps", c.ego_speed},
                          {"vehicle_speed_mps", c.vehicle_speed}});
  }
  j["collisions"] = collisions;
  Json traffic;
  traffic["flow_rate_vph"] = log.scenario.traffic.flow_rate_vph;
  traffic["vehicles"] = log.drivers.size();
  int yielded = 0, preempted = 0;
  for (const auto& d : log.drivers) {
    if (d.actual == world::Decision::kYield) ++yielded;
    if (d.actual == world::Decision::kPreempt && d.interacted) ++preempted;
  }
  traffic["yielded"] = yielded;
  traffic["preempted_interacting"] = preempted;
  j["traffic"] = traffic;
  Json drivers = Json::array();
  for (const auto& d : log.drivers) {
    drivers.push_back({{"id", d.id},
                       {"lane", d.lane},
                       {"actual", std::string(world::ToString(d.actual))},
                       {"actual_time_s", d.actual_time},
                       {"interacted", d.interacted},
                       {"threshold_h", d.traits.threshold_h},
                       {"delay_threshold_s", d.traits.delay_threshold},
                       {"reaction_time_s", d.traits.reaction_time},
                       {"noncompliant", d.traits.noncompliant}});
  }
  j["drivers"] = drivers;
  j["metrics"] = metrics;
  j["tracking"] = Json::parse(eval::TrackingJson(eval::ComputeTracking(log)));
  RoundJsonNumbers(j);  // 11.37, not 11.370000000000001 (common/format.h)
  return j.dump(2) + "\n";
}

std::string SceneJson(const sim::Scenario& scenario) {
  Json j;
  j["scenario"] = scenario.name;
  j["planner"] = scenario.planner.name;
  Json inter = Json::object();
  JsonWriter w{inter};
  world::IntersectionParams params = scenario.intersection;
  params.VisitFields(w);
  j["intersection"] = inter;
  // the signal plan (enabled false: no signal), field names as in the scenario's signal:
  Json signal = Json::object();
  JsonWriter sw{signal};
  world::SignalPlan plan = scenario.signal;
  plan.VisitFields(sw);
  j["signal"] = signal;
  const auto& v = scenario.ego.vehicle;
  j["ego"] = {{"length_m", v.length_m},
              {"width_m", v.width_m},
              {"height_m", v.height_m},
              {"rear_overhang_m", v.rear_overhang_m},
              {"wheel_radius_m", v.wheel_radius_m}};
  j["threshold_h_mps2"] = scenario.planner.icmp.threshold_h_mps2;
  return j.dump(2) + "\n";
}

std::vector<std::filesystem::path> WriteRunOutputs(const RunLog& log,
                                                   const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> written;
  auto write = [&](const char* name, const std::string& content) {
    WriteFileAtomic(dir / name, content);
    written.push_back(dir / name);
  };
  // the logs first, the summary last: a summary on disk means the run's outputs are complete
  write("scenario.yaml", SaveScenarioYaml(log.scenario));
  write("tracks.csv", TracksCsv(log));
  write("ego.csv", EgoCsv(log));
  write("drivers.csv", DriversCsv(log));
  write("plans.jsonl", PlansJsonl(log));
  write("summary.json", SummaryJson(log));
  return written;
}

}  // namespace turnlab::logs
