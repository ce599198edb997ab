#include "logs/run_folder.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string_view>
#include <vector>

#include "common/format.h"
#include "logs/csv_table.h"
#include "sim/scenario_loader.h"

namespace turnlab::logs {
using sim::CollisionRecord;
using sim::DriverOutcome;
using sim::EgoSample;
using sim::LoadScenarioFile;
using sim::PlanRecord;
using sim::RunLog;
using sim::RunStatus;
using sim::VehicleSample;

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTimeSlack = 1e-6;   // [s] of the files' rounding of times
constexpr double kMaxBoxSize = 20.0;  // [m] the largest vehicle a scenario has (traffic.length_m)

world::Decision ParseDecision(const std::string& s, const std::function<void(std::string)>& fail) {
  if (s == "none") return world::Decision::kNone;
  if (s == "yield") return world::Decision::kYield;
  if (s == "preempt") return world::Decision::kPreempt;
  fail("decision \"" + s + "\": expected none, yield or preempt");
  return world::Decision::kNone;
}

RunStatus ParseStatus(const std::string& s, const std::function<void(std::string)>& fail) {
  for (const RunStatus r :
       {RunStatus::kCompleted, RunStatus::kCollision, RunStatus::kTimeout, RunStatus::kError}) {
    if (s == ToString(r)) return r;
  }
  fail("status \"" + s + "\": expected completed, collision, timeout or error");
  return RunStatus::kError;
}

/// 1-based line of byte offset `at` in `text`.
int LineAt(const std::string& text, std::size_t at) {
  at = std::min(at, text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

/// 1-based line of the first occurrence of "key" in `text`, or 1.
int LineOfKey(const std::string& text, const std::string& key) {
  const std::size_t at = text.find("\"" + key + "\"");
  return at == std::string::npos ? 1 : LineAt(text, at);
}

/// "LINE: key KEY = NUMBER" for the number nlohmann's overflow message `what` quotes ("number
/// overflow parsing '1e400'"), found in `text` with the key before it; "1" when not found.
std::string OverflowPlace(const std::string& text, const std::string& what) {
  const std::size_t open = what.find('\''), close = what.rfind('\'');
  if (open == std::string::npos || close <= open) return "1";
  const std::string number = what.substr(open + 1, close - open - 1);
  const std::size_t at = text.find(number);
  if (at == std::string::npos) return "1";
  std::string place = std::to_string(LineAt(text, at));
  const std::size_t key_end = text.rfind("\":", at);
  const std::size_t key_start =
      key_end == std::string::npos ? key_end : text.rfind('"', key_end - 1);
  if (key_start != std::string::npos) {
    place += ": key " + text.substr(key_start + 1, key_end - key_start - 1);
  }
  return place + " = " + number;
}

// ---------------------------------------------------------------------------------------------

void ReadSummary(const fs::path& path, RunLog& log) {
  const std::string text = ReadRunFile(path);
  const std::string where = path.string();
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw RunFolderError(where + ":" + std::to_string(LineAt(text, e.byte)) + ": not valid JSON (" +
                         e.what() + ")");
  } catch (const Json::out_of_range& e) {  // a number beyond a double's range, e.g. 1e400
    throw RunFolderError(where + ":" + OverflowPlace(text, e.what()) +
                         ": expected a finite number (" + e.what() + ")");
  }
  std::string key;  // the key being read, for the message
  auto fail = [&](const std::string& what) {
    throw RunFolderError(where + ":" + std::to_string(LineOfKey(text, key)) + ": " + what);
  };
  // a number of the file: JSON reads 1e400 as infinity, which no run writes
  auto number = [&](const Json& obj, const char* name) {
    const double x = obj.at(name).get<double>();
    if (!std::isfinite(x)) fail("key " + std::string(name) + ": expected a finite number");
    return x;
  };
  try {
    key = "planner";
    log.planner = j.at("planner").at("name").get<std::string>();
    key = "status";
    log.status = ParseStatus(j.at("status").get<std::string>(), fail);
    key = "message";
    log.message = j.at("message").get<std::string>();
    key = "duration_s";
    log.end_time = number(j, "duration_s");
    // a run ends by its scenario's duration_s at the latest (ego.csv's times are bound by it)
    if (log.end_time < 0.0 || log.end_time > log.scenario.duration_s + 1.0) {
      fail("key duration_s = " + FormatG(log.end_time, 6) + ": expected a time in [0, " +
           FormatG(log.scenario.duration_s, 6) + "] s, the scenario's duration_s");
    }
    key = "travel_time_s";
    const Json& ego = j.at("ego");
    log.travel_time = ego.at("travel_time_s").is_null() ? -1.0 : number(ego, "travel_time_s");
    key = "collisions";
    for (const Json& c : j.at("collisions")) {
      CollisionRecord r;
      r.t = number(c, "t");
      r.vehicle_id = c.at("vehicle").get<int>();
      r.point = {number(c, "x"), number(c, "y")};
      r.ego_speed = number(c, "ego_speed_mps");
      r.vehicle_speed = number(c, "vehicle_speed_mps");
      log.collisions.push_back(r);
    }
    key = "drivers";
    for (const Json& d : j.at("drivers")) {
      DriverOutcome o;
      o.id = d.at("id").get<int>();
      o.lane = d.at("lane").get<int>();
      o.actual = ParseDecision(d.at("actual").get<std::string>(), fail);
      o.actual_time = number(d, "actual_time_s");
      o.interacted = d.at("interacted").get<bool>();
      o.traits.threshold_h = number(d, "threshold_h");
      o.traits.delay_threshold = number(d, "delay_threshold_s");
      o.traits.reaction_time = number(d, "reaction_time_s");
      o.traits.noncompliant = d.at("noncompliant").get<bool>();
      log.drivers.push_back(o);
    }
  } catch (const Json::exception& e) {
    fail(std::string("key ") + key + ": " + e.what());
  }
}

void ReadEgo(const fs::path& path, RunLog& log) {
  const CsvTable csv(path);
  auto col = [&](std::string_view n) { return csv.Column(n); };
  const std::size_t t = col("t"), x = col("x"), y = col("y"), yaw = col("yaw"),
                    speed = col("speed"), accel = col("accel"), yaw_rate = col("yaw_rate"),
                    steer = col("steer"), cmd_accel = col("cmd_accel"),
                    cmd_steer = col("cmd_steer"), ref_s = col("ref_s"), ref_x = col("ref_x"),
                    ref_y = col("ref_y"), ref_yaw = col("ref_yaw"), ref_speed = col("ref_speed"),
                    ref_accel = col("ref_accel"), err_lat = col("err_lateral"),
                    err_head = col("err_heading"), err_station = col("err_station"),
                    err_speed = col("err_speed"), path_s = col("path_s");
  const char* names[] = {"chassis", "wheel_fl", "wheel_fr", "wheel_rl", "wheel_rr"};
  std::size_t pose_cols[5][7];
  for (int k = 0; k < 5; ++k) {
    int c = 0;
    for (const char* comp : {"x", "y", "z", "qw", "qx", "qy", "qz"}) {
      pose_cols[k][c++] = col(std::string(names[k]) + "_" + comp);
    }
  }
  log.ego.resize(csv.rows());
  for (std::size_t r = 0; r < csv.rows(); ++r) {
    EgoSample& e = log.ego[r];
    VehicleState& s = e.state;
    s.t = csv.Number(r, t);
    if (r > 0 && s.t < log.ego[r - 1].state.t) csv.Fail(csv.Line(r), "column t goes back in time");
    // the run's end bounds the samples, and so the frames a render makes of them
    if (s.t < 0.0 || s.t > log.end_time + kTimeSlack) {
      csv.Fail(csv.Line(r), "column t = " + FormatG(s.t, 6) + ": expected a time in [0, " +
                                FormatG(log.end_time, 6) + "] s (duration_s of summary.json)");
    }
    s.position = {csv.Number(r, x), csv.Number(r, y)};
    s.yaw = csv.Number(r, yaw);
    s.speed = csv.Number(r, speed);
    s.accel = csv.Number(r, accel);
    s.yaw_rate = csv.Number(r, yaw_rate);
    s.steer = csv.Number(r, steer);
    e.controls = {csv.Number(r, cmd_accel), csv.Number(r, cmd_steer)};
    e.reference.t = s.t;
    e.reference.s = csv.Number(r, ref_s);
    e.reference.position = {csv.Number(r, ref_x), csv.Number(r, ref_y)};
    e.reference.yaw = csv.Number(r, ref_yaw);
    e.reference.speed = csv.Number(r, ref_speed);
    e.reference.accel = csv.Number(r, ref_accel);
    e.errors = {csv.Number(r, err_lat), csv.Number(r, err_head), csv.Number(r, err_station),
                csv.Number(r, err_speed)};
    e.path_s = csv.Number(r, path_s);
    vehicles::Pose3* poses[] = {&e.chassis, &e.wheels[0], &e.wheels[1], &e.wheels[2], &e.wheels[3]};
    for (int k = 0; k < 5; ++k) {
      const auto& c = pose_cols[k];
      *poses[k] = {csv.Number(r, c[0]), csv.Number(r, c[1]), csv.Number(r, c[2]),
                   csv.Number(r, c[3]), csv.Number(r, c[4]), csv.Number(r, c[5]),
                   csv.Number(r, c[6])};
    }
  }
}

/// tracks.csv (poses, sorted by track and frame, the ego the last track) joined with drivers.csv
/// (driver memory, by recording instant) on track id and time.
void ReadVehicles(const fs::path& tracks_path, const fs::path& drivers_path, RunLog& log) {
  const CsvTable tracks(tracks_path);
  const std::size_t id = tracks.Column("track_id"), ms = tracks.Column("timestamp_ms"),
                    x = tracks.Column("x"), y = tracks.Column("y"), psi = tracks.Column("psi_rad"),
                    length = tracks.Column("length"), width = tracks.Column("width");
  tracks.Column("vx");  // required by the format, not kept
  tracks.Column("vy");
  // the rows of each track, in the order INTERACTION's reader demands
  std::map<std::pair<int, long long>, std::size_t> rows;  // (track, ms) -> row
  std::vector<double> times;
  for (std::size_t r = 0; r < tracks.rows(); ++r) {
    const int vid = tracks.Integer(r, id);
    const long long t_ms = std::llround(tracks.Number(r, ms));
    if (r > 0) {
      const int prev = tracks.Integer(r - 1, id);
      if (vid < prev)
        tracks.Fail(tracks.Line(r), "track_id goes down: rows must be sorted by track");
      if (vid == prev && t_ms <= std::llround(tracks.Number(r - 1, ms))) {
        tracks.Fail(tracks.Line(r),
                    "timestamp_ms does not increase within track " + std::to_string(vid));
      }
    }
    const double t = static_cast<double>(t_ms) / 1000.0;
    if (t < 0.0 || t > log.end_time + kTimeSlack) {
      tracks.Fail(tracks.Line(r),
                  "column timestamp_ms = " + FormatG(t * 1000.0, 6) + ": expected a time in [0, " +
                      FormatG(log.end_time * 1000.0, 6) + "] ms (duration_s of summary.json)");
    }
    rows[{vid, t_ms}] = r;
    times.push_back(t);
  }
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  log.record_times = times;
  const int ego = tracks.rows() > 0 ? tracks.Integer(tracks.rows() - 1, id) : 0;

  const CsvTable drivers(drivers_path);
  auto dc = [&](std::string_view n) { return drivers.Column(n); };
  const std::size_t d_t = dc("t"), d_id = dc("track_id"), d_lane = dc("lane"), d_s = dc("s"),
                    d_speed = dc("speed"), d_accel = dc("accel"), d_decision = dc("decision"),
                    d_interacting = dc("interacting"), d_committed = dc("committed"),
                    d_ac = dc("a_c"), d_tl = dc("t_l"), d_released = dc("released"),
                    d_braking = dc("braking_for_ego");
  std::vector<bool> used(tracks.rows(), false);
  for (std::size_t dr = 0; dr < drivers.rows(); ++dr) {
    const int vid = drivers.Integer(dr, d_id);
    const double t_s = drivers.Number(dr, d_t);
    const auto it = rows.find({vid, std::llround(t_s * 1000.0)});
    if (vid == ego || it == rows.end()) {
      drivers.Fail(drivers.Line(dr), "track_id " + std::to_string(vid) +
                                         " at t = " + FormatG(t_s, 6) + " s has no row in " +
                                         tracks_path.filename().string());
    }
    const std::size_t r = it->second;
    used[r] = true;
    VehicleSample v;
    v.t = static_cast<double>(std::llround(tracks.Number(r, ms))) / 1000.0;
    v.id = vid;
    v.lane = drivers.Integer(dr, d_lane);
    v.s = drivers.Number(dr, d_s);
    v.state.t = v.t;
    v.state.position = {tracks.Number(r, x), tracks.Number(r, y)};
    v.state.yaw = tracks.Number(r, psi);
    v.state.speed = drivers.Number(dr, d_speed);
    v.state.accel = drivers.Number(dr, d_accel);
    v.box = {tracks.Number(r, length), tracks.Number(r, width)};
    for (const auto& [value, name] : {std::pair{v.box.length, "length"}, {v.box.width, "width"}}) {
      if (!(value > 0.0 && value <= kMaxBoxSize)) {
        tracks.Fail(tracks.Line(r), std::string("column ") + name + " = " + FormatG(value, 6) +
                                        ": expected a size in (0, " + FormatG(kMaxBoxSize, 6) +
                                        "] m");
      }
    }
    world::DriverMemory& m = v.memory;
    const int line = drivers.Line(dr);
    m.decision = ParseDecision(drivers.Text(dr, d_decision),
                               [&](const std::string& w) { drivers.Fail(line, w); });
    m.interacting = drivers.Flag(dr, d_interacting);
    m.committed = drivers.Flag(dr, d_committed);
    const double a_c = drivers.Number(dr, d_ac), t_l = drivers.Number(dr, d_tl);
    m.a_c = a_c == -999.0 ? kInf : a_c;  // written as -999 when undefined
    m.t_l = t_l < 0.0 ? kInf : t_l;      // written as -1 when infinite
    m.released = drivers.Flag(dr, d_released);
    m.braking_for_ego = drivers.Flag(dr, d_braking);
    log.vehicles.push_back(v);
  }
  for (std::size_t r = 0; r < tracks.rows(); ++r) {
    const int vid = tracks.Integer(r, id);
    if (!used[r] && vid != ego) {
      tracks.Fail(tracks.Line(r), "track " + std::to_string(vid) + " at timestamp_ms " +
                                      FormatG(tracks.Number(r, ms), 10) + " has no row in " +
                                      drivers_path.filename().string());
    }
  }
}

double NumberOrInf(const Json& j) { return j.is_null() ? kInf : j.get<double>(); }

void ReadPlans(const fs::path& path, RunLog& log) {
  const std::string text = ReadRunFile(path);
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    const std::string where = path.string() + ":" + std::to_string(n);
    PlanRecord p;
    try {
      const Json j = Json::parse(line);
      p.t = j.at("t").get<double>();
      const std::string decision = j.at("decision").get<std::string>();
      if (decision != "go" && decision != "yield") {
        throw RunFolderError(where + ": decision \"" + decision + "\": expected go or yield");
      }
      planner::PlanResult& r = p.result;
      r.decision = decision == "go" ? planner::PlanDecision::kGo : planner::PlanDecision::kYield;
      r.cooperating_vehicle = j.at("cooperating_vehicle").get<int>();
      r.predicted_preempt = j.at("predicted_preempt").get<std::vector<int>>();
      if (j.contains("also_yielding")) {  // absent in logs written before 2026-12-25
        r.also_yielding = j.at("also_yielding").get<std::vector<int>>();
      }
      r.rolling_mismatch = j.at("rolling_mismatch").get<bool>();
      r.solve_time_ms = j.at("solve_time_ms").get<double>();
      r.message = j.at("message").get<std::string>();
      for (const Json& c : j.at("candidates")) {
        planner::CandidateRecord cr;
        cr.vehicle_id = c.at("vehicle").get<int>();
        cr.lane = c.at("lane").get<int>();
        cr.feasible = c.at("feasible").get<bool>();
        cr.t_p = NumberOrInf(c.at("t_p"));
        cr.t_f = NumberOrInf(c.at("t_f"));
        cr.t_e = NumberOrInf(c.at("t_e"));
        cr.a_c = NumberOrInf(c.at("a_c"));
        for (const Json& q : c.at("conflict_points")) {
          cr.conflict_points.push_back({q.at(0).get<double>(), q.at(1).get<double>()});
        }
        cr.reason = c.at("reason").get<std::string>();
        r.candidates.push_back(std::move(cr));
      }
      for (const Json& q : j.at("trajectory")) {
        TrajectoryPoint tp;
        tp.t = q.at(0).get<double>();
        tp.position = {q.at(1).get<double>(), q.at(2).get<double>()};
        tp.speed = q.at(3).get<double>();
        r.trajectory.points.push_back(tp);
      }
    } catch (const Json::exception& e) {
      throw RunFolderError(where + ": " + e.what());
    }
    if (!log.plans.empty() && p.t < log.plans.back().t) {
      throw RunFolderError(where + ": t goes back in time");
    }
    if (p.t < 0.0 || p.t > log.end_time + kTimeSlack) {
      throw RunFolderError(where + ": t = " + FormatG(p.t, 6) + ": expected a time in [0, " +
                           FormatG(log.end_time, 6) + "] s (duration_s of summary.json)");
    }
    log.plans.push_back(std::move(p));
  }
}

}  // namespace

RunLog ReadRunFolder(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw RunFolderError(dir.string() + ": not a run folder");
  RunLog log;
  const fs::path scenario = dir / "scenario.yaml";
  if (!fs::exists(dir / "summary.json", ec)) {
    throw RunFolderError(dir.string() +
                         ": not a run folder (no summary.json; turnlab run writes one per run)");
  }
  if (!fs::exists(scenario, ec)) {
    throw RunFolderError(scenario.string() +
                         ": missing (run folders written before scenario.yaml existed cannot be "
                         "re-scored or rendered: run the scenario again)");
  }
  log.scenario = LoadScenarioFile(scenario);
  ReadSummary(dir / "summary.json", log);
  ReadEgo(dir / "ego.csv", log);
  ReadVehicles(dir / "tracks.csv", dir / "drivers.csv", log);
  ReadPlans(dir / "plans.jsonl", log);
  return log;
}

}  // namespace turnlab::logs
