#include "eval/metrics.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <stdexcept>

#include "common/format.h"
#include "planner/oriented_box.h"
#include "planner/ttc.h"
#include "sim/simulation.h"

namespace turnlab::eval {
using sim::DriverOutcome;
using sim::EgoSample;
using sim::MakeIntersection;
using sim::PlanRecord;
using sim::RunLog;
using sim::RunStatus;
using sim::VehicleSample;

namespace {

using Json = nlohmann::ordered_json;
using planner::OrientedBox;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kEps = 1e-9;

// ---------------------------------------------------------------------------------------------
// swept footprints on a grid

/// A footprint at one instant.
struct TimedBox {
  double t = 0.0;
  OrientedBox box;
};

/// Signed distance [m] from `p` to the rectangle `b`: negative inside.
double SignedDistance(const OrientedBox& b, const Vec2& p) {
  const Vec2 d = p - b.center;
  const Vec2 u = b.axis();
  const double qx = std::abs(Dot(d, u)) - 0.5 * b.length;
  const double qy = std::abs(Cross(u, d)) - 0.5 * b.width;
  if (qx > 0.0 || qy > 0.0) return std::hypot(std::max(qx, 0.0), std::max(qy, 0.0));
  return std::max(qx, qy);
}

struct Bounds {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0;
  double x1 = -std::numeric_limits<double>::infinity(), y1 = x1;
  void Add(const Vec2& p) {
    x0 = std::min(x0, p.x);
    y0 = std::min(y0, p.y);
    x1 = std::max(x1, p.x);
    y1 = std::max(y1, p.y);
  }
  void Add(const OrientedBox& b) {
    for (const Vec2& c : b.Corners()) Add(c);
  }
  bool Empty() const { return !(x0 <= x1 && y0 <= y1); }
  Bounds Intersect(const Bounds& o) const {
    Bounds r;
    r.x0 = std::max(x0, o.x0);
    r.y0 = std::max(y0, o.y0);
    r.x1 = std::min(x1, o.x1);
    r.y1 = std::min(y1, o.y1);
    return r;
  }
};

/// A window of the square grid of cell size h aligned to multiples of h: cells (i, j) for
/// i in [i0, i0 + nx), j in [j0, j0 + ny), centres ((i + 0.5) h, (j + 0.5) h).
struct GridWindow {
  double h = 0.05;
  long i0 = 0, j0 = 0;
  long nx = 0, ny = 0;

  static GridWindow Covering(const Bounds& b, double h) {
    GridWindow g;
    g.h = h;
    if (b.Empty()) return g;
    g.i0 = static_cast<long>(std::floor(b.x0 / h));
    g.j0 = static_cast<long>(std::floor(b.y0 / h));
    g.nx = static_cast<long>(std::floor(b.x1 / h)) - g.i0 + 1;
    g.ny = static_cast<long>(std::floor(b.y1 / h)) - g.j0 + 1;
    return g;
  }
  long size() const { return nx * ny; }
  Vec2 Centre(long i, long j) const { return {(i + 0.5) * h, (j + 0.5) * h}; }  // global i, j
};

/// First and last instant index at which each cell centre of `g` lies in the footprint (-1:
/// never), for the instants `boxes` (sorted by time).
struct Occupancy {
  GridWindow g;
  std::vector<int> first, last;
};

Occupancy Rasterise(const std::vector<TimedBox>& boxes, const GridWindow& g) {
  Occupancy o{g, std::vector<int>(static_cast<std::size_t>(g.size()), -1),
              std::vector<int>(static_cast<std::size_t>(g.size()), -1)};
  if (g.size() == 0) return o;
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const OrientedBox& b = boxes[k].box;
    const auto corners = b.Corners();
    Bounds bb;
    bb.Add(b);
    // rows whose centre y lies within the box's y extent
    const long ja = std::max(g.j0, static_cast<long>(std::ceil(bb.y0 / g.h - 0.5)));
    const long jb = std::min(g.j0 + g.ny - 1, static_cast<long>(std::floor(bb.y1 / g.h - 0.5)));
    for (long j = ja; j <= jb; ++j) {
      const double y = (j + 0.5) * g.h;
      // x interval of the convex quadrilateral on the line y
      double xa = std::numeric_limits<double>::infinity(), xb = -xa;
      for (int e = 0; e < 4; ++e) {
        const Vec2 p = corners[e], q = corners[(e + 1) % 4];
        if ((p.y - y) * (q.y - y) > 0.0) continue;
        if (p.y == q.y) {
          xa = std::min({xa, p.x, q.x});
          xb = std::max({xb, p.x, q.x});
        } else {
          const double x = p.x + (q.x - p.x) * (y - p.y) / (q.y - p.y);
          xa = std::min(xa, x);
          xb = std::max(xb, x);
        }
      }
      if (!(xa <= xb)) continue;
      const long ia = std::max(g.i0, static_cast<long>(std::ceil(xa / g.h - 0.5)));
      const long ib = std::min(g.i0 + g.nx - 1, static_cast<long>(std::floor(xb / g.h - 0.5)));
      for (long i = ia; i <= ib; ++i) {
        const std::size_t c = static_cast<std::size_t>((j - g.j0) * g.nx + (i - g.i0));
        if (o.first[c] < 0) o.first[c] = static_cast<int>(k);
        o.last[c] = static_cast<int>(k);
      }
    }
  }
  return o;
}

/// Entry time of point p whose first occupied instant is k: the zero crossing of the signed
/// distance between instants k - 1 and k, linearly interpolated.
double EntryTime(const std::vector<TimedBox>& boxes, int k, const Vec2& p) {
  if (k <= 0) return boxes.front().t;
  const double d0 = SignedDistance(boxes[k - 1].box, p), d1 = SignedDistance(boxes[k].box, p);
  if (d0 <= 0.0 || d1 >= d0) return boxes[k].t;
  const double u = std::clamp(d0 / (d0 - d1), 0.0, 1.0);
  return boxes[k - 1].t + u * (boxes[k].t - boxes[k - 1].t);
}

/// Exit time of point p whose last occupied instant is k (the run's last instant: its time).
double ExitTime(const std::vector<TimedBox>& boxes, int k, const Vec2& p) {
  if (k + 1 >= static_cast<int>(boxes.size())) return boxes.back().t;
  const double d0 = SignedDistance(boxes[k].box, p), d1 = SignedDistance(boxes[k + 1].box, p);
  if (d1 <= 0.0 || d0 >= d1) return boxes[k].t;
  const double u = std::clamp(-d0 / (d1 - d0), 0.0, 1.0);
  return boxes[k].t + u * (boxes[k + 1].t - boxes[k].t);
}

std::vector<TimedBox> EgoBoxes(const RunLog& log) {
  const auto& vp = log.scenario.ego.vehicle;
  std::vector<TimedBox> out;
  out.reserve(log.ego.size());
  for (const EgoSample& e : log.ego) {
    out.push_back({e.state.t, planner::FootprintBox(e.state, vp.box(), vp.center_offset_m())});
  }
  return out;
}

/// A vehicle's footprints at its records, with poses linearly interpolated in between so no
/// step moves it by more than a quarter of its length (or turns it by more than 0.05 rad).
std::vector<TimedBox> VehicleBoxes(const std::vector<const VehicleSample*>& samples) {
  std::vector<TimedBox> out;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const VehicleSample& b = *samples[k];
    const OrientedBox bb = planner::FootprintBox(b.state, b.box);
    if (k > 0) {
      const VehicleSample& a = *samples[k - 1];
      const double dist = Distance(a.state.position, b.state.position);
      const double dyaw = std::remainder(b.state.yaw - a.state.yaw, 2.0 * std::numbers::pi);
      const double step = 0.25 * std::min(a.box.length, b.box.length);
      const int n =
          std::max(1, static_cast<int>(std::ceil(std::max(dist / step, std::abs(dyaw) / 0.05))));
      for (int s = 1; s < n; ++s) {
        const double u = static_cast<double>(s) / n;
        OrientedBox m = bb;
        m.center = a.state.position + (b.state.position - a.state.position) * u;
        m.yaw = a.state.yaw + dyaw * u;
        m.length = a.box.length + (b.box.length - a.box.length) * u;
        m.width = a.box.width + (b.box.width - a.box.width) * u;
        out.push_back({a.t + (b.t - a.t) * u, m});
      }
    }
    out.push_back({b.t, bb});
  }
  return out;
}

/// PET of every vehicle whose swept footprint meets the ego's (see metrics.h).
std::vector<VehiclePet> ComputePets(const RunLog& log, double h) {
  std::vector<VehiclePet> pets;
  if (log.ego.empty() || log.vehicles.empty()) return pets;
  const std::vector<TimedBox> ego = EgoBoxes(log);
  std::map<int, std::vector<const VehicleSample*>> by_id;
  for (const VehicleSample& v : log.vehicles) by_id[v.id].push_back(&v);

  Bounds ego_bounds, all_vehicles;
  for (const TimedBox& b : ego) ego_bounds.Add(b.box);
  std::map<int, std::vector<TimedBox>> vehicle_boxes;
  std::map<int, Bounds> vehicle_bounds;
  for (const auto& [id, samples] : by_id) {
    auto& boxes = vehicle_boxes[id] = VehicleBoxes(samples);
    Bounds b;
    for (const TimedBox& t : boxes) b.Add(t.box);
    vehicle_bounds[id] = b;
    all_vehicles.Add(Vec2{b.x0, b.y0});
    all_vehicles.Add(Vec2{b.x1, b.y1});
  }
  const Bounds region = ego_bounds.Intersect(all_vehicles);
  if (region.Empty()) return pets;
  const GridWindow g = GridWindow::Covering(region, h);
  const Occupancy ego_occ = Rasterise(ego, g);

  for (const auto& [id, boxes] : vehicle_boxes) {
    const Bounds vb = vehicle_bounds[id].Intersect(region);
    if (vb.Empty()) continue;
    GridWindow w = GridWindow::Covering(vb, h);
    // keep the window inside the ego grid
    const long i1 = std::min(w.i0 + w.nx, g.i0 + g.nx), j1 = std::min(w.j0 + w.ny, g.j0 + g.ny);
    w.i0 = std::max(w.i0, g.i0);
    w.j0 = std::max(w.j0, g.j0);
    w.nx = std::max(0L, i1 - w.i0);
    w.ny = std::max(0L, j1 - w.j0);
    if (w.size() == 0) continue;
    const Occupancy occ = Rasterise(boxes, w);
    VehiclePet p;
    p.vehicle_id = id;
    p.ego_enter = p.vehicle_enter = std::numeric_limits<double>::infinity();
    p.ego_exit = p.vehicle_exit = -std::numeric_limits<double>::infinity();
    long cells = 0;
    for (long j = 0; j < w.ny; ++j) {
      for (long i = 0; i < w.nx; ++i) {
        const std::size_t c = static_cast<std::size_t>(j * w.nx + i);
        if (occ.first[c] < 0) continue;
        const std::size_t ce =
            static_cast<std::size_t>((j + w.j0 - g.j0) * g.nx + (i + w.i0 - g.i0));
        if (ego_occ.first[ce] < 0) continue;
        ++cells;
        const Vec2 q = g.Centre(i + w.i0, j + w.j0);
        p.ego_enter = std::min(p.ego_enter, EntryTime(ego, ego_occ.first[ce], q));
        p.ego_exit = std::max(p.ego_exit, ExitTime(ego, ego_occ.last[ce], q));
        p.vehicle_enter = std::min(p.vehicle_enter, EntryTime(boxes, occ.first[c], q));
        p.vehicle_exit = std::max(p.vehicle_exit, ExitTime(boxes, occ.last[c], q));
      }
    }
    if (cells == 0) continue;
    p.area_m2 = static_cast<double>(cells) * h * h;
    p.ego_first = p.ego_enter <= p.vehicle_enter;
    p.pet = p.ego_first ? p.vehicle_enter - p.ego_exit : p.ego_enter - p.vehicle_exit;
    pets.push_back(p);
  }
  return pets;
}

// ---------------------------------------------------------------------------------------------
// conflict zones (lane bands) and intention prediction

/// Time [s] at which the ego's footprint first overlaps the band of each crossed oncoming lane
/// (|x - centre_x| <= lane_width / 2), -1 when never; indexed by lane.
std::vector<double> LaneEntryTimes(const RunLog& log, const world::Intersection& inter) {
  const auto& lanes = inter.oncoming_lanes();
  const double half = inter.params().lane_width_m / 2.0;
  std::vector<double> entry(lanes.size(), -1.0);
  const auto& vp = log.scenario.ego.vehicle;
  for (const EgoSample& e : log.ego) {
    const auto corners = planner::FootprintBox(e.state, vp.box(), vp.center_offset_m()).Corners();
    double x0 = corners[0].x, x1 = corners[0].x;
    for (const Vec2& c : corners) {
      x0 = std::min(x0, c.x);
      x1 = std::max(x1, c.x);
    }
    for (std::size_t l = 0; l < lanes.size(); ++l) {
      if (entry[l] >= 0.0) continue;
      if (x1 >= lanes[l].center_x - half && x0 <= lanes[l].center_x + half) entry[l] = e.state.t;
    }
  }
  return entry;
}

/// The last planning cycle at or before t, or nullptr.
const PlanRecord* CycleAt(const RunLog& log, double t) {
  const PlanRecord* found = nullptr;
  for (const PlanRecord& p : log.plans) {
    if (p.t <= t + kEps) found = &p;
  }
  return found;
}

/// Vehicles tried in a cycle: its candidate records, then its cooperating vehicle and the ones
/// predicted to preempt (in case a planner names them without candidate records).
std::vector<int> TriedVehicles(const planner::PlanResult& r) {
  std::vector<int> ids;
  auto add = [&](int id) {
    if (id != 0 && std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
  };
  for (const auto& c : r.candidates) add(c.vehicle_id);
  add(r.cooperating_vehicle);
  for (const int id : r.also_yielding) add(id);
  for (const int id : r.predicted_preempt) add(id);
  return ids;
}

std::string Predicted(const planner::PlanResult& r, int id) {
  if (r.PredictsYield(id)) return "yield";
  if (std::find(r.predicted_preempt.begin(), r.predicted_preempt.end(), id) !=
      r.predicted_preempt.end()) {
    return "preempt";
  }
  return "none";
}

std::vector<PredictionRecord> Predictions(const RunLog& log, const std::vector<VehiclePet>& pets,
                                          const std::vector<double>& lane_entry,
                                          double first_zone_t) {
  std::map<int, const DriverOutcome*> drivers;
  for (const DriverOutcome& d : log.drivers) drivers[d.id] = &d;
  std::map<int, int> lane_of;
  for (const VehicleSample& v : log.vehicles) lane_of[v.id] = v.lane;
  for (const DriverOutcome& d : log.drivers) lane_of[d.id] = d.lane;

  auto make = [&](const PlanRecord& cycle, int id, bool at_commitment) {
    PredictionRecord r;
    r.vehicle_id = id;
    r.cycle_t = cycle.t;
    r.at_commitment = at_commitment;
    r.predicted = Predicted(cycle.result, id);
    const auto d = drivers.find(id);
    r.actual = d == drivers.end() ? "none" : std::string(world::ToString(d->second->actual));
    const auto p = std::find_if(pets.begin(), pets.end(),
                                [id](const VehiclePet& x) { return x.vehicle_id == id; });
    if (p != pets.end()) {
      r.order_actual = p->ego_first ? "yield" : "preempt";
    } else {
      const auto l = lane_of.find(id);
      const bool ego_crossed = l != lane_of.end() && l->second >= 0 &&
                               l->second < static_cast<int>(lane_entry.size()) &&
                               lane_entry[static_cast<std::size_t>(l->second)] >= 0.0;
      r.order_actual = ego_crossed ? "yield" : "none";
    }
    return r;
  };

  std::vector<PredictionRecord> out;
  if (first_zone_t >= 0.0) {
    if (const PlanRecord* cycle = CycleAt(log, first_zone_t)) {
      for (const int id : TriedVehicles(cycle->result)) out.push_back(make(*cycle, id, false));
    }
    return out;
  }
  // no crossing: each committed driver at the last cycle up to its commitment that tried it
  // (a vehicle that can no longer stop comfortably stops being a candidate, so the cycle at the
  // commitment itself rarely tries it)
  for (const auto& [id, d] : drivers) {
    if (d->actual_time < 0.0) continue;
    const PlanRecord* found = nullptr;
    for (const PlanRecord& p : log.plans) {
      if (p.t > d->actual_time + kEps) break;
      const auto tried = TriedVehicles(p.result);
      if (std::find(tried.begin(), tried.end(), id) != tried.end()) found = &p;
    }
    if (found != nullptr) out.push_back(make(*found, id, true));
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// formatting

Json Num(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

void Validate(const MetricsOptions& o) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("MetricsOptions: ") + what);
  };
  require(o.pet_cell_m > 0.0 && std::isfinite(o.pet_cell_m), "pet_cell_m must be > 0");
  require(o.sg_window_s > 0.0, "sg_window_s must be > 0");
  require(o.sg_order >= 2, "sg_order must be >= 2 (the jerk is the second derivative)");
  require(o.jerk_rate_hz > 0.0, "jerk_rate_hz must be > 0");
  require(o.ttc_horizon_s > 0.0 && o.ttc_inflate_m >= 0.0, "TTC horizon > 0 and inflate >= 0");
  require(o.far_line_m >= 0.0 && std::isfinite(o.far_line_m), "far_line_m must be >= 0");
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = p * (static_cast<double>(v.size()) - 1.0);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, v.size() - 1);
  return v[i] + (v[j] - v[i]) * (pos - static_cast<double>(i));
}

}  // namespace

TimingStats PlannerTiming(const RunLog& log) {
  TimingStats s;
  std::vector<double> times;
  for (const auto& p : log.plans) times.push_back(p.result.solve_time_ms);
  s.cycles = static_cast<int>(times.size());
  if (times.empty()) return s;
  s.median_ms = Percentile(times, 0.5);
  s.p99_ms = Percentile(times, 0.99);
  s.max_ms = *std::max_element(times.begin(), times.end());
  return s;
}

std::vector<double> SavitzkyGolay(const std::vector<double>& y, double dt, int window, int order,
                                  int derivative) {
  if (window % 2 == 0 || window <= order || order < derivative || derivative < 0 ||
      static_cast<int>(y.size()) < window || !(dt > 0.0)) {
    throw std::invalid_argument(
        "SavitzkyGolay: needs an odd window > order >= derivative >= 0, "
        "at least `window` samples and dt > 0");
  }
  const int n = window, m = window / 2, p = order + 1;
  // least squares on tau = sample offset from the window centre (in samples)
  Eigen::MatrixXd a(n, p);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < p; ++k) a(i, k) = std::pow(static_cast<double>(i - m), k);
  }
  const Eigen::MatrixXd pinv = (a.transpose() * a).ldlt().solve(a.transpose());  // p x n
  // weights for evaluating the derivative at every position e of the window
  auto weights = [&](int e) {
    Eigen::RowVectorXd d = Eigen::RowVectorXd::Zero(p);
    const double tau = e - m;
    for (int k = derivative; k < p; ++k) {
      double c = 1.0;
      for (int r = 0; r < derivative; ++r) c *= (k - r);
      d(k) = c * std::pow(tau, k - derivative);
    }
    return Eigen::RowVectorXd(d * pinv);
  };
  std::vector<Eigen::RowVectorXd> w(static_cast<std::size_t>(n));
  for (int e = 0; e < n; ++e) w[static_cast<std::size_t>(e)] = weights(e);
  const double scale = std::pow(dt, -derivative);
  const int size = static_cast<int>(y.size());
  std::vector<double> out(y.size());
  for (int i = 0; i < size; ++i) {
    const int start = std::clamp(i - m, 0, size - n);
    const Eigen::RowVectorXd& wi = w[static_cast<std::size_t>(i - start)];
    double s = 0.0;
    for (int k = 0; k < n; ++k) s += wi(k) * y[static_cast<std::size_t>(start + k)];
    out[static_cast<std::size_t>(i)] = s * scale;
  }
  return out;
}

ConfusionCounts CountPredictions(const std::vector<PredictionRecord>& records,
                                 std::string PredictionRecord::*actual) {
  ConfusionCounts c;
  for (const PredictionRecord& r : records) {
    const std::string& a = r.*actual;
    if (r.predicted == "preempt" && a == "preempt") ++c.tp;
    if (r.predicted == "preempt" && a == "yield") ++c.fp;
    if (r.predicted == "yield" && a == "yield") ++c.tn;
    if (r.predicted == "yield" && a == "preempt") ++c.fn;
  }
  return c;
}

std::string PhaseAtFirstZone(const world::SignalPlan& plan, double first_zone_t) {
  if (!plan.enabled || first_zone_t < 0.0) return "none";
  return std::string(world::PhaseName(plan.StateAt(first_zone_t).phase));
}

double TimeAtStation(const std::vector<EgoSample>& ego, double station) {
  for (std::size_t i = 0; i < ego.size(); ++i) {
    if (ego[i].path_s < station) continue;
    if (i == 0) return ego[0].state.t;
    const EgoSample &a = ego[i - 1], &b = ego[i];
    const double w = (station - a.path_s) / (b.path_s - a.path_s);
    return a.state.t + w * (b.state.t - a.state.t);
  }
  return kNaN;
}

RunMetrics ComputeMetrics(const RunLog& log, const MetricsOptions& options) {
  Validate(options);
  RunMetrics m;
  const world::Intersection inter = MakeIntersection(log.scenario);
  const auto& vp = log.scenario.ego.vehicle;

  // PET per vehicle and per run
  m.pets = ComputePets(log, options.pet_cell_m);
  for (const VehiclePet& p : m.pets) {
    if (p.pet > options.pet_conflict_max_s) continue;
    ++m.pet_vehicles;
    if (p.pet < options.pet_severe_s) ++m.severe_conflicts;
    if (!(p.pet >= m.pet_s)) {  // NaN at first
      m.pet_s = p.pet;
      m.pet_vehicle = p.vehicle_id;
    }
  }
  m.no_conflict = m.pet_vehicles == 0;

  // travel time, censored at the run duration
  m.crossed = log.travel_time >= 0.0;
  m.timed_out = log.status == RunStatus::kTimeout;
  m.travel_time_s = m.crossed ? log.travel_time : log.scenario.duration_s;
  m.travel_time_far_s = TimeAtStation(log.ego, inter.exit_line_s() + options.far_line_m);
  if (std::isnan(m.travel_time_far_s) && log.status != RunStatus::kCompleted) {
    m.travel_time_far_s = log.scenario.duration_s;  // censored like travel_time_s
  }

  // filtered speed, acceleration, jerk and yaw rate from t = 0 to the exit (or the end)
  const double dt = log.scenario.simulation.physics_dt_s;
  const int window = 2 * static_cast<int>(std::lround(options.sg_window_s / dt / 2.0)) + 1;
  const double t_end = m.crossed ? log.travel_time : log.end_time;
  if (static_cast<int>(log.ego.size()) >= window) {
    std::vector<double> speed, yaw_rate;
    for (const EgoSample& e : log.ego) {
      speed.push_back(e.state.speed);
      yaw_rate.push_back(e.state.yaw_rate);
    }
    const auto v = SavitzkyGolay(speed, dt, window, options.sg_order, 0);
    const auto a = SavitzkyGolay(speed, dt, window, options.sg_order, 1);
    const auto j = SavitzkyGolay(speed, dt, window, options.sg_order, 2);
    const auto w = SavitzkyGolay(yaw_rate, dt, window, options.sg_order, 0);
    const double t0 = log.ego.front().state.t;
    for (std::size_t i = 0; i < log.ego.size(); ++i) {
      if (log.ego[i].state.t > t_end + kEps) break;
      m.max_decel_mps2 = std::max(m.max_decel_mps2, -a[i]);
      m.max_lat_accel_mps2 = std::max(m.max_lat_accel_mps2, std::abs(v[i] * w[i]));
    }
    // 10 Hz resampling: the filter output at the physics step nearest to k / rate
    for (int k = 0;; ++k) {
      const double t = k / options.jerk_rate_hz;
      if (t > t_end - t0 + kEps) break;
      const long i = std::lround(t / dt);
      if (i >= static_cast<long>(j.size())) break;
      m.jerk_samples.push_back(j[static_cast<std::size_t>(i)]);
    }
  }
  if (!m.jerk_samples.empty()) {
    const double n = static_cast<double>(m.jerk_samples.size());
    double sum = 0.0, sq = 0.0;
    int over = 0;
    m.jerk_min = m.jerk_max = m.jerk_samples.front();
    for (const double x : m.jerk_samples) {
      sum += x;
      sq += x * x;
      if (std::abs(x) > options.jerk_threshold_mps3) ++over;
      m.jerk_min = std::min(m.jerk_min, x);
      m.jerk_max = std::max(m.jerk_max, x);
    }
    m.jerk_mean = sum / n;
    m.jerk_rms = std::sqrt(sq / n);
    double ss = 0.0;
    for (const double x : m.jerk_samples) ss += (x - m.jerk_mean) * (x - m.jerk_mean);
    m.jerk_sd = m.jerk_samples.size() > 1 ? std::sqrt(ss / (n - 1.0)) : 0.0;
    m.jerk_share_over_1 = over / n;
  }

  // min TTC (eq. 18) of the executed ego state against every vehicle at the recording instants
  if (!log.ego.empty()) {
    std::size_t ei = 0;
    for (const VehicleSample& s : log.vehicles) {
      while (ei + 1 < log.ego.size() && log.ego[ei].state.t < s.t - kEps) ++ei;
      const VehicleState& e = log.ego[ei].state;
      const double ttc =
          planner::TimeToCollision(e, vp.box(), s.state, s.box, options.ttc_horizon_s,
                                   options.ttc_inflate_m, vp.center_offset_m(), 0.0);
      if (ttc < m.ttc_min_s) {
        m.ttc_min_s = ttc;
        m.ttc_min_t = s.t;
        m.ttc_min_vehicle = s.id;
      }
    }
  }

  // collisions
  m.collisions = static_cast<int>(log.collisions.size());
  m.collision = m.collisions > 0 || log.status == RunStatus::kCollision;

  // planner time per cycle
  const TimingStats timing = PlannerTiming(log);
  m.planner_cycles = timing.cycles;
  m.planner_median_ms = timing.median_ms;
  m.planner_p99_ms = timing.p99_ms;
  m.planner_max_ms = timing.max_ms;

  // intention prediction
  const std::vector<double> lane_entry = LaneEntryTimes(log, inter);
  for (const double t : lane_entry) {
    if (t >= 0.0 && (m.first_zone_t < 0.0 || t < m.first_zone_t)) m.first_zone_t = t;
  }
  m.predictions = Predictions(log, m.pets, lane_entry, m.first_zone_t);
  m.turn_phase = PhaseAtFirstZone(log.scenario.signal, m.first_zone_t);
  if (m.turn_phase != "none") m.turn_cycle_s = log.scenario.signal.CycleTime(m.first_zone_t);
  m.pred = CountPredictions(m.predictions, &PredictionRecord::actual);
  m.pred_order = CountPredictions(m.predictions, &PredictionRecord::order_actual);
  return m;
}

std::vector<MetricColumn> RunMetrics::Columns() const {
  auto b = [](const char* name, bool x) { return MetricColumn{name, x ? 1.0 : 0.0, true}; };
  auto i = [](const char* name, int x) { return MetricColumn{name, static_cast<double>(x), true}; };
  return {
      {"pet_s", pet_s, false},
      i("pet_vehicle", pet_vehicle),
      i("pet_vehicles", pet_vehicles),
      i("severe_conflicts", severe_conflicts),
      b("no_conflict", no_conflict),
      {"travel_time_s", travel_time_s, false},
      b("crossed", crossed),
      b("timed_out", timed_out),
      {"jerk_mean", jerk_mean, false},
      {"jerk_sd", jerk_sd, false},
      {"jerk_rms", jerk_rms, false},
      {"jerk_share_over_1", jerk_share_over_1, false},
      {"jerk_min", jerk_min, false},
      {"jerk_max", jerk_max, false},
      i("jerk_samples", static_cast<int>(jerk_samples.size())),
      {"ttc_min_s", std::isfinite(ttc_min_s) ? ttc_min_s : kNaN, false},
      b("ttc_finite", std::isfinite(ttc_min_s)),
      {"ttc_min_t", ttc_min_t, false},
      i("ttc_min_vehicle", ttc_min_vehicle),
      i("collisions", collisions),
      b("collision", collision),
      {"max_decel_mps2", max_decel_mps2, false},
      {"max_lat_accel_mps2", max_lat_accel_mps2, false},
      i("planner_cycles", planner_cycles),
      {"planner_median_ms", planner_median_ms, false},
      {"planner_p99_ms", planner_p99_ms, false},
      {"planner_max_ms", planner_max_ms, false},
      {"first_zone_t", first_zone_t, false},
      i("pred_records", static_cast<int>(predictions.size())),
      i("pred_tp", pred.tp),
      i("pred_fp", pred.fp),
      i("pred_tn", pred.tn),
      i("pred_fn", pred.fn),
      i("pred_order_tp", pred_order.tp),
      i("pred_order_fp", pred_order.fp),
      i("pred_order_tn", pred_order.tn),
      i("pred_order_fn", pred_order.fn),
  };
}

std::vector<MetricColumn> RunMetrics::SignalColumns() const {
  return {{"travel_time_far_s", travel_time_far_s, false}, {"turn_cycle_s", turn_cycle_s, false}};
}

std::string MetricsJson(const RunMetrics& m) {
  Json j;
  std::vector<MetricColumn> columns = m.Columns();
  for (const MetricColumn& c : m.SignalColumns()) columns.push_back(c);
  for (const MetricColumn& c : columns) {
    if (c.count) {
      j[c.name] = static_cast<long long>(c.value);  // counts and flags as JSON integers
    } else {
      j[c.name] = Num(c.value);
    }
  }
  Json pets = Json::array();
  for (const VehiclePet& p : m.pets) {
    pets.push_back({{"vehicle", p.vehicle_id},
                    {"pet_s", Num(p.pet)},
                    {"first", p.ego_first ? "ego" : "vehicle"},
                    {"ego_enter_s", Num(p.ego_enter)},
                    {"ego_exit_s", Num(p.ego_exit)},
                    {"vehicle_enter_s", Num(p.vehicle_enter)},
                    {"vehicle_exit_s", Num(p.vehicle_exit)},
                    {"area_m2", Num(p.area_m2)}});
  }
  j["turn_phase"] = m.turn_phase;
  j["pets"] = pets;
  Json preds = Json::array();
  for (const PredictionRecord& r : m.predictions) {
    preds.push_back({{"vehicle", r.vehicle_id},
                     {"cycle_t", r.cycle_t},
                     {"at_commitment", r.at_commitment},
                     {"predicted", r.predicted},
                     {"actual", r.actual},
                     {"order_actual", r.order_actual}});
  }
  j["predictions"] = preds;
  Json jerk = Json::array();
  for (const double x : m.jerk_samples) jerk.push_back(std::round(x * 1e4) / 1e4);
  j["jerk_samples_mps3"] = jerk;
  RoundJsonNumbers(j);  // 11.37, not 11.370000000000001 (common/format.h)
  return j.dump();
}

std::string MetricsJson(const RunLog& log) {
  try {
    return MetricsJson(ComputeMetrics(log));
  } catch (const std::exception& e) {
    return Json{{"error", e.what()}}.dump();
  }
}

}  // namespace turnlab::eval
