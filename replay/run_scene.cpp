#include "replay/run_scene.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string_view>

#include "logs/csv_table.h"

namespace turnlab::replay {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr double kEps = 1e-6;

// The run folder's files: read and split by logs/csv_table.h, whose RunFolderError is bad input
// (exit 2, as std::invalid_argument) like logs::RunFolderError.
using logs::CsvTable;
std::string Slurp(const fs::path& p) { return logs::ReadRunFile(p); }

// Reads numbered fields of a VisitFields struct from a JSON object (missing keys keep defaults).
struct JsonReader {
  const Json& j;
  void operator()(const FieldInfo& f, double& x) {
    if (auto it = j.find(std::string(f.name)); it != j.end()) x = it->get<double>();
  }
  void operator()(const FieldInfo& f, int& x) {
    if (auto it = j.find(std::string(f.name)); it != j.end()) x = it->get<int>();
  }
  void operator()(const FieldInfo& f, bool& x) {
    if (auto it = j.find(std::string(f.name)); it != j.end()) x = it->get<bool>();
  }
  void operator()(const FieldInfo& f, std::string& x) {
    if (auto it = j.find(std::string(f.name)); it != j.end()) x = it->get<std::string>();
  }
};
struct JsonWriter {
  Json& j;
  void operator()(const FieldInfo& f, double& x) { j[std::string(f.name)] = x; }
  void operator()(const FieldInfo& f, int& x) { j[std::string(f.name)] = x; }
  void operator()(const FieldInfo& f, bool& x) { j[std::string(f.name)] = x; }
  void operator()(const FieldInfo& f, std::string& x) { j[std::string(f.name)] = x; }
};

Json ParseJson(const std::string& text, const std::string& where) {
  Json j = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object())
    throw logs::RunFolderError(where + ": not a valid JSON object");
  return j;
}

SceneInfo ReadSceneJson(const fs::path& path) {
  const std::string where = path.string();
  const Json j = ParseJson(Slurp(path), where);
  SceneInfo s;
  try {
    s.scenario = j.value("scenario", "");
    s.planner = j.value("planner", "");
    JsonReader r{j.at("intersection")};
    s.intersection.VisitFields(r);
    const Json& ego = j.at("ego");
    s.ego_length_m = ego.at("length_m").get<double>();
    s.ego_width_m = ego.at("width_m").get<double>();
    s.ego_height_m = ego.at("height_m").get<double>();
    s.ego_rear_overhang_m = ego.at("rear_overhang_m").get<double>();
    s.ego_wheel_radius_m = ego.at("wheel_radius_m").get<double>();
    s.threshold_h_mps2 = j.at("threshold_h_mps2").get<double>();
  } catch (const Json::exception& e) {
    throw logs::RunFolderError(where + ": " + e.what());
  }
  if (const auto errors = s.intersection.Validate(); !errors.empty()) {
    throw logs::RunFolderError(where + ": intersection." + errors.front());
  }
  return s;
}

std::vector<EgoRow> ReadEgo(const fs::path& path) {
  const CsvTable csv(path);
  const std::size_t t = csv.Column("t"), x = csv.Column("x"), y = csv.Column("y"),
                    speed = csv.Column("speed");
  const char* names[] = {"chassis", "wheel_fl", "wheel_fr", "wheel_rl", "wheel_rr"};
  std::array<std::array<std::size_t, 7>, 5> pose_cols;
  for (int k = 0; k < 5; ++k) {
    int c = 0;
    for (const char* comp : {"x", "y", "z", "qw", "qx", "qy", "qz"}) {
      pose_cols[k][c++] = csv.Column(std::string(names[k]) + "_" + comp);
    }
  }
  csv.RequireSorted(t);
  std::vector<EgoRow> rows(csv.rows());
  for (std::size_t r = 0; r < csv.rows(); ++r) {
    EgoRow& e = rows[r];
    e.t = csv.Number(r, t);
    e.x = csv.Number(r, x);
    e.y = csv.Number(r, y);
    e.speed = csv.Number(r, speed);
    for (int k = 0; k < 5; ++k) {
      const auto& c = pose_cols[k];
      const render::Vec3 p{csv.Number(r, c[0]), csv.Number(r, c[1]), csv.Number(r, c[2])};
      const render::Quaternion q{csv.Number(r, c[4]), csv.Number(r, c[5]), csv.Number(r, c[6]),
                                 csv.Number(r, c[3])};
      if (k == 0) {
        e.chassis = p;
        e.chassis_orientation = q;
      } else {
        e.wheels[k - 1] = {p, q};
      }
    }
  }
  if (rows.empty()) throw logs::RunFolderError(path.string() + ": no rows");
  return rows;
}

std::vector<TrackRow> ReadTracks(const fs::path& path) {
  const CsvTable csv(path);
  const std::size_t id = csv.Column("track_id"), ms = csv.Column("timestamp_ms"),
                    x = csv.Column("x"), y = csv.Column("y"), vx = csv.Column("vx"),
                    vy = csv.Column("vy"), psi = csv.Column("psi_rad"),
                    length = csv.Column("length"), width = csv.Column("width");
  csv.RequireSorted(ms);
  std::vector<TrackRow> rows;
  for (std::size_t r = 0; r < csv.rows(); ++r) {
    TrackRow row{csv.Number(r, ms) / 1000.0, csv.Integer(r, id),    csv.Number(r, x),
                 csv.Number(r, y),           csv.Number(r, vx),     csv.Number(r, vy),
                 csv.Number(r, psi),         csv.Number(r, length), csv.Number(r, width)};
    if (row.id != 0) rows.push_back(row);
  }
  return rows;
}

std::vector<DriverRow> ReadDrivers(const fs::path& path) {
  const CsvTable csv(path);
  const std::size_t t = csv.Column("t"), id = csv.Column("track_id"),
                    decision = csv.Column("decision"), a_c = csv.Column("a_c");
  csv.RequireSorted(t);
  std::vector<DriverRow> rows;
  for (std::size_t r = 0; r < csv.rows(); ++r) {
    DriverRow row{csv.Number(r, t), csv.Integer(r, id), csv.Text(r, decision), csv.Number(r, a_c)};
    if (row.decision != "none" && row.decision != "yield" && row.decision != "preempt") {
      csv.Fail(csv.Line(r),
               "column decision: \"" + row.decision + "\": expected none, yield or preempt");
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<PlanRow> ReadPlans(const fs::path& path) {
  const std::string text = Slurp(path);
  std::vector<PlanRow> rows;
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    const std::string where = path.string() + ":" + std::to_string(n);
    const Json j = ParseJson(line, where);
    PlanRow p;
    try {
      p.t = j.at("t").get<double>();
      p.decision = j.at("decision").get<std::string>();
      p.cooperating_vehicle = j.at("cooperating_vehicle").get<int>();
      p.predicted_preempt = j.value("predicted_preempt", std::vector<int>{});
      p.message = j.value("message", "");
      for (const Json& c : j.at("candidates")) {
        for (const Json& q : c.at("conflict_points")) {
          p.conflict_points.push_back({q.at(0).get<double>(), q.at(1).get<double>()});
        }
      }
      for (const Json& q : j.at("trajectory")) {
        p.trajectory.push_back({q.at(0).get<double>(), q.at(1).get<double>(), q.at(2).get<double>(),
                                q.at(3).get<double>()});
      }
    } catch (const Json::exception& e) {
      throw logs::RunFolderError(where + ": " + e.what());
    }
    if (!rows.empty() && p.t < rows.back().t)
      throw logs::RunFolderError(where + ": t goes back in time");
    rows.push_back(std::move(p));
  }
  return rows;
}

double YawOf(const render::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

double LerpAngle(double a, double b, double u) {
  double d = std::remainder(b - a, 2.0 * std::numbers::pi);
  return a + d * u;
}

// [begin, end) index ranges of consecutive rows with the same time
template <class Row>
std::vector<std::pair<std::size_t, std::size_t>> Instants(const std::vector<Row>& rows) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (out.empty() || rows[i].t > rows[out.back().first].t + kEps) {
      out.push_back({i, i + 1});
    } else {
      out.back().second = i + 1;
    }
  }
  return out;
}

// index of the last instant with time <= t, or -1
template <class Row>
int InstantAt(const std::vector<Row>& rows,
              const std::vector<std::pair<std::size_t, std::size_t>>& inst, double t) {
  int lo = -1;
  for (int hi = static_cast<int>(inst.size()); hi - lo > 1;) {
    const int mid = (lo + hi) / 2;
    if (rows[inst[mid].first].t <= t + kEps) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return lo;
}

std::string Ids(const std::vector<int>& ids) {
  std::string s;
  for (int id : ids) s += (s.empty() ? "#" : ", #") + std::to_string(id);
  return s;
}

}  // namespace

std::string SceneJson(const sim::Scenario& scenario) {
  Json j;
  j["scenario"] = scenario.name;
  j["planner"] = scenario.planner.name;
  Json inter = Json::object();
  JsonWriter w{inter};
  world::IntersectionParams params = scenario.intersection;
  params.VisitFields(w);
  j["intersection"] = inter;
  const auto& v = scenario.ego.vehicle;
  j["ego"] = {{"length_m", v.length_m},
              {"width_m", v.width_m},
              {"height_m", v.height_m},
              {"rear_overhang_m", v.rear_overhang_m},
              {"wheel_radius_m", v.wheel_radius_m}};
  j["threshold_h_mps2"] = scenario.planner.icmp.threshold_h_mps2;
  return j.dump(2) + "\n";
}

ReplayRun ReadRunFolder(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw logs::RunFolderError(dir.string() + ": not a folder");
  ReplayRun run;
  const fs::path summary = dir / "summary.json";
  const Json sj = ParseJson(Slurp(summary), summary.string());
  if (!sj.contains("duration_s") || !sj["duration_s"].is_number()) {
    throw logs::RunFolderError(summary.string() + ": missing number duration_s");
  }
  run.duration_s = sj["duration_s"].get<double>();
  if (!fs::exists(dir / "scene.json")) {
    throw logs::RunFolderError(
        (dir / "scene.json").string() +
        ": missing (the run was written before turnlab recorded its scene; run it "
        "again)");
  }
  run.scene = ReadSceneJson(dir / "scene.json");
  run.ego = ReadEgo(dir / "ego.csv");
  run.tracks = ReadTracks(dir / "tracks.csv");
  run.drivers = ReadDrivers(dir / "drivers.csv");
  run.plans = ReadPlans(dir / "plans.jsonl");
  return run;
}

render::StaticScene ToStaticScene(const world::Intersection& intersection) {
  using render::Marking;
  using render::SurfaceKind;
  render::StaticScene s;
  const world::IntersectionParams& p = intersection.params();
  const double w = p.lane_width_m, m = 0.5 * p.median_width_m;
  const double a = intersection.box_half();
  const double cw = p.crosswalk_width_m;
  const double stop = intersection.stop_line_distance();
  const double e = stop + p.approach_length_m;  // the end of every leg
  const auto cross = [&](double h) {
    return std::vector<Vec2>{{-h, -e}, {h, -e}, {h, -h}, {e, -h}, {e, h},   {h, h},
                             {h, e},   {-h, e}, {-h, h}, {-e, h}, {-e, -h}, {-h, -h}};
  };
  s.surfaces.push_back({SurfaceKind::kSidewalk, cross(a + 3.0), {}});
  s.surfaces.push_back({SurfaceKind::kAsphalt, cross(a), {}});
  const double in_edge = m + p.approach_lanes * w, out_edge = m + p.exit_lanes * w;
  for (int leg = 0; leg < 4; ++leg) {
    // the east leg (approach lanes on its north half, traffic heading west), turned by
    // leg * 90 degrees: north, west, south
    const double yaw = leg * 0.5 * std::numbers::pi;
    const auto Rv = [&](std::vector<Vec2> pts) {
      for (Vec2& q : pts) q = Rotate(q, yaw);
      return pts;
    };
    if (m > 0.05) {
      s.surfaces.push_back(
          {SurfaceKind::kMedian, Rv({{stop, -m}, {e, -m}, {e, m}, {stop, m}}), {}});
    } else {
      Marking centre;
      centre.points = Rv({{stop, 0.0}, {e, 0.0}});
      centre.width = 0.2;
      s.markings.push_back(centre);
    }
    for (int k = 1; k < p.approach_lanes; ++k) {
      const double y = m + k * w;
      Marking solid;  // solid lane lines close to the stop line
      solid.points = Rv({{stop, y}, {stop + 12.0, y}});
      s.markings.push_back(solid);
      Marking dashed;
      dashed.points = Rv({{stop + 12.0, y}, {e, y}});
      dashed.dashed = true;
      s.markings.push_back(dashed);
    }
    for (int k = 1; k < p.exit_lanes; ++k) {
      Marking dashed;
      dashed.points = Rv({{a + cw, -(m + k * w)}, {e, -(m + k * w)}});
      dashed.dashed = true;
      s.markings.push_back(dashed);
    }
    Marking edge_in, edge_out;
    edge_in.points = Rv({{a + cw, in_edge - 0.3}, {e, in_edge - 0.3}});
    edge_out.points = Rv({{a + cw, -(out_edge - 0.3)}, {e, -(out_edge - 0.3)}});
    s.markings.push_back(edge_in);
    s.markings.push_back(edge_out);
    s.stop_lines.push_back({Rotate({stop, m}, yaw), Rotate({stop, in_edge}, yaw), 0.45});
    if (cw >= 1.0) {
      s.crosswalks.push_back(
          {Rotate({a + 0.5 * cw, -a}, yaw), Rotate({a + 0.5 * cw, a}, yaw), cw, 0.5, 0.6});
    }
  }
  return s;
}

render::FrameScene ToFrameScene(const ReplayRun& run, double t) {
  render::FrameScene f;
  f.time = t;
  const SceneInfo& sc = run.scene;

  // the ego: the ego.csv row nearest to t (100 Hz)
  const auto it = std::lower_bound(run.ego.begin(), run.ego.end(), t,
                                   [](const EgoRow& r, double v) { return r.t < v; });
  std::size_t ei = static_cast<std::size_t>(it - run.ego.begin());
  if (ei == run.ego.size() ||
      (ei > 0 && std::abs(run.ego[ei - 1].t - t) <= std::abs(run.ego[ei].t - t))) {
    ei = ei == 0 ? 0 : ei - 1;
  }
  const EgoRow& er = run.ego[ei];
  render::Vehicle ego;
  ego.pose = {{er.chassis.x, er.chassis.y}, YawOf(er.chassis_orientation)};
  ego.length = sc.ego_length_m;
  ego.width = sc.ego_width_m;
  ego.height = sc.ego_height_m;
  ego.role = render::VehicleRole::kEgo;
  ego.wheels.assign(er.wheels.begin(), er.wheels.end());
  ego.wheel_radius = sc.ego_wheel_radius_m;
  ego.label = "ego";
  f.vehicles.push_back(ego);

  // the latest plan at t
  const PlanRow* plan = nullptr;
  for (auto p = std::upper_bound(run.plans.begin(), run.plans.end(), t + kEps,
                                 [](double v, const PlanRow&r) { return v < r.t; });
       p != run.plans.begin();) {
    plan = &*(p - 1);
    break;
  }
  const int coop = plan ? plan->cooperating_vehicle : 0;

  // drivers' decisions and a_c at the latest recording instant
  const auto dinst = Instants(run.drivers);
  const int di = InstantAt(run.drivers, dinst, t);
  const DriverRow* coop_driver = nullptr;
  const auto DriverOf = [&](int id) -> const DriverRow* {
    if (di < 0) return nullptr;
    for (std::size_t k = dinst[di].first; k < dinst[di].second; ++k) {
      if (run.drivers[k].id == id) return &run.drivers[k];
    }
    return nullptr;
  };
  if (coop > 0) coop_driver = DriverOf(coop);

  // oncoming vehicles: interpolated between the recording instants around t
  const auto tinst = Instants(run.tracks);
  const int ti = InstantAt(run.tracks, tinst, t);
  if (ti >= 0) {
    const auto [b0, e0] = tinst[ti];
    const double t0 = run.tracks[b0].t;
    const bool has_next = ti + 1 < static_cast<int>(tinst.size());
    for (std::size_t k = b0; k < e0; ++k) {
      const TrackRow& r0 = run.tracks[k];
      const TrackRow* r1 = nullptr;
      if (has_next) {
        for (std::size_t q = tinst[ti + 1].first; q < tinst[ti + 1].second; ++q) {
          if (run.tracks[q].id == r0.id) r1 = &run.tracks[q];
        }
      }
      render::Vehicle v;
      if (r1 != nullptr) {
        const double u = std::clamp((t - t0) / (r1->t - t0), 0.0, 1.0);
        v.pose = {{r0.x + (r1->x - r0.x) * u, r0.y + (r1->y - r0.y) * u},
                  LerpAngle(r0.psi, r1->psi, u)};
      } else {  // leaving the road or past the last instant: carried on at its velocity
        const double dt = t - t0;
        v.pose = {{r0.x + r0.vx * dt, r0.y + r0.vy * dt}, r0.psi};
      }
      v.length = r0.length;
      v.width = r0.width;
      v.label = "#" + std::to_string(r0.id);
      if (const DriverRow* d = DriverOf(r0.id)) {
        if (d->decision == "yield") v.role = render::VehicleRole::kYielding;
        if (d->decision == "preempt") v.role = render::VehicleRole::kPreempting;
      }
      if (r0.id == coop) v.role = render::VehicleRole::kCooperating;
      f.vehicles.push_back(v);
    }
  }

  if (plan != nullptr) {
    f.planned_path.push_back({er.x, er.y});
    for (const auto& q : plan->trajectory) {
      if (q[0] > t + kEps) f.planned_path.push_back({q[1], q[2]});
    }
    if (f.planned_path.size() < 2) f.planned_path.clear();
    for (const Vec2& c : plan->conflict_points) f.conflict_points.push_back({c, 0.35, {}});
  }

  // the HUD: time, speed, decision, the cooperating vehicle's a_c against H (paper eq. 4)
  f.hud.time = t;
  f.hud.ego_speed = er.speed;
  if (plan != nullptr) {
    f.hud.decision = plan->decision;
    if (coop > 0) f.hud.decision += ", #" + std::to_string(coop) + " predicted to yield";
    if (coop_driver != nullptr && coop_driver->a_c > -998.0) {
      f.hud.a_c = coop_driver->a_c;
      f.hud.threshold_h = sc.threshold_h_mps2;
    }
    if (!plan->predicted_preempt.empty()) {
      f.hud.lines.push_back("predicted to go first: " + Ids(plan->predicted_preempt));
    }
    std::string msg = sc.planner + ": " + plan->message;
    if (msg.size() > 56) msg = msg.substr(0, 53) + "...";
    f.hud.lines.push_back(msg);
    f.hud.lines.push_back("amber cooperating · green yielding · red preempting");
  }
  return f;
}

std::vector<render::FrameScene> ToFrameScenes(const ReplayRun& run, double fps) {
  const double end = run.ego.back().t;
  const int n = static_cast<int>(std::floor(end * fps + kEps)) + 1;
  std::vector<render::FrameScene> frames;
  frames.reserve(n);
  for (int k = 0; k < n; ++k) frames.push_back(ToFrameScene(run, k / fps));
  return frames;
}

}  // namespace turnlab::replay
