#include "datasets/naturalistic_data.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <stdexcept>

#include "common/angles.h"
#include "common/format.h"
#include "common/random.h"
#include "sim/simulation.h"

namespace turnlab::datasets {
using sim::EgoSample;
using sim::MakeIntersection;
using sim::PlannerFactory;
using sim::PlanRecord;
using sim::RunLog;
using sim::RunScenario;
using sim::RunStatus;
using sim::Scenario;
using sim::VehicleSample;

namespace {

constexpr double kTimeEps = 1e-6;  // [s] matching of recording instants

// Where the executed reference-point path first crosses the vertical line x = x_line heading
// west after sample `from`: the crossing point, or nothing.
bool ExecutedCrossing(const std::vector<EgoSample>& ego, std::size_t from, double x_line,
                      Vec2* point) {
  for (std::size_t i = std::max<std::size_t>(from, 1); i < ego.size(); ++i) {
    const Vec2 a = ego[i - 1].state.position, b = ego[i].state.position;
    if (a.x > x_line && b.x <= x_line) {
      const double f = (a.x - x_line) / (a.x - b.x);
      *point = {x_line, a.y + f * (b.y - a.y)};
      return true;
    }
  }
  return false;
}

}  // namespace

std::vector<InteractionRow> ExtractInteractions(const RunLog& log,
                                                const world::Intersection& intersection,
                                                const InteractionOptions& options, int run) {
  std::vector<InteractionRow> rows;
  // the commit instant: the last "commit" of the plan log (an abort may have come before)
  double t_commit = -1.0;
  for (const PlanRecord& p : log.plans) {
    if (p.result.message == "commit") t_commit = p.t;
  }
  if (t_commit < 0.0) return rows;
  std::size_t k = 0;
  while (k < log.ego.size() && log.ego[k].state.t < t_commit - kTimeEps) ++k;
  if (k == log.ego.size()) return rows;
  const VehicleState& ego = log.ego[k].state;

  // the approach frame: x along the approach heading, y to its left
  const double approach = intersection.nominal_path().HeadingAt(0.0);
  const Vec2 ex = Heading(approach), ey = Heading(approach + kPi / 2.0);

  std::map<int, std::vector<const VehicleSample*>> by_lane;
  for (const VehicleSample& v : log.vehicles) {
    if (std::abs(v.t - t_commit) < kTimeEps) by_lane[v.lane].push_back(&v);
  }
  const auto& lanes = intersection.oncoming_lanes();
  for (auto& [lane_index, vehicles] : by_lane) {
    if (lane_index < 0 || lane_index >= static_cast<int>(lanes.size())) continue;
    const world::OncomingLane& lane = lanes[lane_index];
    Vec2 cross;
    if (!ExecutedCrossing(log.ego, k, lane.center_x, &cross)) continue;
    const double cross_s = lane.StationOf(cross);
    std::sort(vehicles.begin(), vehicles.end(),
              [](const VehicleSample* a, const VehicleSample* b) { return a->s > b->s; });
    const VehicleSample* preceding = nullptr;
    int recorded = 0;
    for (const VehicleSample* v : vehicles) {
      if (v->s - v->box.length > lane.zone_out_s) continue;  // cleared the ego's path
      if (recorded >= options.max_per_lane) break;
      const double d = cross_s - v->s;
      if (preceding != nullptr && d > options.max_distance_m) break;
      InteractionRow r;
      r.run = run;
      r.seed = log.scenario.seed;
      r.flow_rate_vph = log.scenario.traffic.flow_rate_vph;
      r.lane = lane_index;
      r.vehicle = v->id;
      const Vec2 delta = lane.PositionAt(v->s) - ego.position;
      r.v_l = ego.speed;
      r.b_l = WrapAngle(ego.yaw - approach);
      r.dx = Dot(delta, ex);
      r.dy = Dot(delta, ey);
      r.v_s = v->state.speed;
      r.d = d;
      if (preceding != nullptr) {
        const double gap = preceding->s - preceding->box.length - v->s;
        if (gap <= options.following_range_m) {
          r.following = true;
          r.d_f = gap;
          r.v_f = preceding->state.speed;
        }
      }
      rows.push_back(r);
      ++recorded;
      preceding = v;
    }
  }
  return rows;
}

Scenario SynthScenario(const SynthOptions& options, int run) {
  RandomStream rng = RandomStream(options.seed).Fork("synth/run" + std::to_string(run));
  Scenario s;
  s.name = "synth_" + std::to_string(run);
  s.seed = static_cast<int>(rng.NextU64() % 2147483647ULL);
  s.duration_s = options.duration_s;
  const int group = run % 3;
  const double lo = group == 0   ? options.low_min_vph
                    : group == 1 ? options.low_max_vph
                                 : options.medium_max_vph;
  const double hi = group == 0   ? options.low_max_vph
                    : group == 1 ? options.medium_max_vph
                                 : options.high_max_vph;
  s.traffic.flow_rate_vph = std::round(rng.Uniform(lo, hi));
  if (s.traffic.flow_rate_vph <= lo && group > 0) s.traffic.flow_rate_vph = lo + 1.0;
  s.ego.distance_to_stop_line_m =
      rng.Uniform(options.start_distance_min_m, options.start_distance_max_m);
  s.ego.speed_mps = rng.Uniform(options.start_speed_min_mps, options.start_speed_max_mps);
  // planner.name stays a scenario planner: Synthesize runs the human through a PlannerFactory
  s.simulation.record_dt_s = s.simulation.planning_dt_s;
  return s;
}

HumanTraits SynthHumanTraits(const SynthOptions& options, const Scenario& scenario) {
  RandomStream rng = RandomStream(static_cast<std::uint64_t>(scenario.seed)).Fork("human");
  return DrawHumanTraits(options.human, rng);
}

std::vector<InteractionRow> Synthesize(const SynthOptions& options, SynthStats* stats,
                                       const SynthProgress& progress) {
  if (options.count < 1) throw std::invalid_argument("count: expected at least 1");
  if (options.max_runs < 1) throw std::invalid_argument("max_runs: expected at least 1");
  if (!(options.low_min_vph >= 0.0 && options.low_min_vph < options.low_max_vph &&
        options.low_max_vph < options.medium_max_vph &&
        options.medium_max_vph < options.high_max_vph && options.high_max_vph <= 3600.0)) {
    throw std::invalid_argument(
        "flow groups: expected 0 <= low_min < low_max < medium_max < "
        "high_max <= 3600 veh/h");
  }
  if (const auto errors = options.human.Validate(); !errors.empty()) {
    throw std::invalid_argument("human: " + errors.front());
  }
  SynthStats local;
  SynthStats& st = stats ? *stats : local;
  st = {};
  std::vector<InteractionRow> rows;
  for (int run = 0; run < options.max_runs && static_cast<int>(rows.size()) < options.count;
       ++run) {
    const Scenario scenario = SynthScenario(options, run);
    if (const auto errors = scenario.Validate(); !errors.empty()) {
      throw std::invalid_argument("synth scenario " + std::to_string(run) + ": " + errors.front());
    }
    const HumanTraits traits = SynthHumanTraits(options, scenario);
    const PlannerFactory factory = [&](const world::Intersection& ix) {
      return std::make_unique<HumanDriver>(ix, options.human, traits, scenario.ego.vehicle.box(),
                                           scenario.ego.vehicle.rear_overhang_m);
    };
    const RunLog log = RunScenario(scenario, factory);
    ++st.runs;
    switch (log.status) {
      case RunStatus::kCompleted:
        ++st.completed;
        break;
      case RunStatus::kCollision:
        ++st.collisions;
        break;
      case RunStatus::kTimeout:
        ++st.timeouts;
        break;
      case RunStatus::kError:
        ++st.errors;
        break;
    }
    if (log.status == RunStatus::kCompleted) {
      const world::Intersection intersection = MakeIntersection(scenario);
      for (const InteractionRow& r :
           ExtractInteractions(log, intersection, options.interactions, run)) {
        rows.push_back(r);
        ++st.rows;
        if (r.following) ++st.following_rows;
      }
    }
    if (progress) progress(st);
  }
  return rows;
}

std::string InteractionsCsv(const std::vector<InteractionRow>& rows) {
  std::string out = "run,seed,flow_rate_vph,lane,vehicle,model,v_l,b_l,dx,dy,v_s,d_f,v_f,d\n";
  for (const InteractionRow& r : rows) {
    out += std::to_string(r.run) + "," + std::to_string(r.seed) + "," +
           std::to_string(static_cast<long>(std::lround(r.flow_rate_vph))) + "," +
           std::to_string(r.lane) + "," + std::to_string(r.vehicle) + "," +
           (r.following ? "following" : "leading") + "," + FormatFixed(r.v_l, 6) + "," +
           FormatFixed(r.b_l, 6) + "," + FormatFixed(r.dx, 6) + "," + FormatFixed(r.dy, 6) + "," +
           FormatFixed(r.v_s, 6) + "," + (r.following ? FormatFixed(r.d_f, 6) : "") + "," +
           (r.following ? FormatFixed(r.v_f, 6) : "") + "," + FormatFixed(r.d, 6) + "\n";
  }
  return out;
}

namespace {

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    out.push_back(
        line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  for (auto& f : out) {  // trim blanks and a trailing carriage return
    const auto b = f.find_first_not_of(" \t\r");
    const auto e = f.find_last_not_of(" \t\r");
    f = b == std::string::npos ? std::string() : f.substr(b, e - b + 1);
  }
  return out;
}

}  // namespace

CsvColumns LoadCsvColumns(const std::filesystem::path& path,
                          const std::vector<std::string>& columns,
                          const std::vector<std::pair<std::string, std::string>>& filters) {
  const std::string file = path.string();
  if (columns.empty()) throw CsvError(file + ": no columns requested");
  std::ifstream in(path);
  if (!in) throw CsvError(file + ": cannot open the file (missing or unreadable)");
  std::string line;
  if (!std::getline(in, line) || SplitFields(line) == std::vector<std::string>{""}) {
    throw CsvError(file + ":1: empty file, expected a header of column names");
  }
  const std::vector<std::string> header = SplitFields(line);
  auto column_index = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) {
      std::string known;
      for (const auto& h : header) known += (known.empty() ? "" : ",") + h;
      throw CsvError(file + ":1: no column \"" + name + "\" (columns: " + known + ")");
    }
    return static_cast<int>(it - header.begin());
  };
  std::vector<int> idx;
  for (const auto& c : columns) idx.push_back(column_index(c));
  std::vector<std::pair<int, std::string>> keep;
  for (const auto& [name, value] : filters) keep.push_back({column_index(name), value});

  CsvColumns out;
  out.names = columns;
  std::vector<double> values;
  int line_no = 1;
  int kept = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank line
    ++out.lines_read;
    const std::vector<std::string> fields = SplitFields(line);
    if (fields.size() != header.size()) {
      throw CsvError(file + ":" + std::to_string(line_no) + ": " + std::to_string(fields.size()) +
                     " fields, expected " + std::to_string(header.size()) + " as in the header");
    }
    bool pass = true;
    for (const auto& [i, value] : keep) pass = pass && fields[i] == value;
    if (!pass) continue;
    for (std::size_t j = 0; j < idx.size(); ++j) {
      const std::string& f = fields[idx[j]];
      char* end = nullptr;
      const double x = f.empty() ? 0.0 : std::strtod(f.c_str(), &end);
      if (f.empty() || end != f.c_str() + f.size() || !std::isfinite(x)) {
        throw CsvError(file + ":" + std::to_string(line_no) + ": column \"" + columns[j] +
                       "\": \"" + f + "\" is not a finite number");
      }
      values.push_back(x);
    }
    ++kept;
  }
  if (kept == 0)
    throw CsvError(file + ": no data line" + (filters.empty() ? "" : " passes the filters"));
  out.data.resize(kept, static_cast<Eigen::Index>(columns.size()));
  for (int r = 0; r < kept; ++r) {
    for (std::size_t j = 0; j < columns.size(); ++j)
      out.data(r, j) = values[r * columns.size() + j];
  }
  return out;
}

}  // namespace turnlab::datasets
