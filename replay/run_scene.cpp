#include "replay/run_scene.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "sim/simulation.h"

namespace turnlab::replay {
namespace {

using sim::EgoSample;
using sim::PlanRecord;
using sim::RunLog;
using sim::VehicleSample;

constexpr double kEps = 1e-6;

render::Vec3 PositionOf(const vehicles::Pose3& p) { return {p.x, p.y, p.z}; }
render::Quaternion OrientationOf(const vehicles::Pose3& p) { return {p.qx, p.qy, p.qz, p.qw}; }

double YawOf(const render::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

double LerpAngle(double a, double b, double u) {
  double d = std::remainder(b - a, 2.0 * std::numbers::pi);
  return a + d * u;
}

// [begin, end) index ranges of consecutive vehicle samples with the same time (the recording
// instants with at least one oncoming vehicle)
std::vector<std::pair<std::size_t, std::size_t>> Instants(const std::vector<VehicleSample>& rows) {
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
int InstantAt(const std::vector<VehicleSample>& rows,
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

// Lamp of a signal state.
render::SignalLamp LampOf(const world::SignalState& s) {
  switch (s.phase) {
    case world::SignalPhase::kGreen:
      return render::SignalLamp::kGreen;
    case world::SignalPhase::kYellow:
      return render::SignalLamp::kYellow;
    case world::SignalPhase::kRed:
      break;
  }
  return render::SignalLamp::kRed;
}

// One head per leg at the kerb end of its stop line, lit by the leg's phase: A for the north
// and south legs, B for the east and west legs.
std::vector<render::SignalHead> SignalHeads(const world::Intersection& intersection,
                                            const world::SignalPlan& plan, double t) {
  if (!plan.enabled) return {};
  const world::IntersectionParams& p = intersection.params();
  const double kerb = 0.5 * p.median_width_m + p.approach_lanes * p.lane_width_m + 1.0;
  const double stop = intersection.stop_line_distance();
  const render::SignalLamp a = LampOf(plan.StateAt(t)), b = LampOf(plan.CrossStateAt(t));
  std::vector<render::SignalHead> heads;
  for (int leg = 0; leg < 4; ++leg) {  // east, north, west, south (as ToStaticScene)
    const Vec2 foot = Rotate({stop - 0.3, kerb}, leg * 0.5 * std::numbers::pi);
    heads.push_back({foot, leg % 2 == 1 ? a : b});
  }
  return heads;
}

// The HUD's signal text of the ego's approach: its phase ("all red" apart) and time left.
void SignalHud(const world::SignalPlan& plan, double t, render::Hud& hud) {
  if (!plan.enabled) return;
  const world::SignalState s = plan.StateAt(t);
  hud.signal = s.all_red ? "all red" : std::string(world::PhaseName(s.phase));
  hud.signal_left = s.phase == world::SignalPhase::kRed ? s.time_to_green_s : s.time_to_change_s;
}

render::FrameScene Frame(const RunLog& log, double t, const world::Intersection& intersection);

}  // namespace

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

render::FrameScene ToFrameScene(const RunLog& log, double t) {
  return Frame(log, t, sim::MakeIntersection(log.scenario));
}

namespace {

render::FrameScene Frame(const RunLog& log, double t, const world::Intersection& intersection) {
  render::FrameScene f;
  f.time = t;
  const auto& vp = log.scenario.ego.vehicle;

  // the ego: the sample nearest to t (100 Hz)
  const auto it = std::lower_bound(log.ego.begin(), log.ego.end(), t,
                                   [](const EgoSample& e, double v) { return e.state.t < v; });
  std::size_t ei = static_cast<std::size_t>(it - log.ego.begin());
  if (ei == log.ego.size() ||
      (ei > 0 && std::abs(log.ego[ei - 1].state.t - t) <= std::abs(log.ego[ei].state.t - t))) {
    ei = ei == 0 ? 0 : ei - 1;
  }
  const EgoSample& es = log.ego[ei];
  render::Vehicle ego;
  ego.pose = {{es.chassis.x, es.chassis.y}, YawOf(OrientationOf(es.chassis))};
  ego.length = vp.length_m;
  ego.width = vp.width_m;
  ego.height = vp.height_m;
  ego.role = render::VehicleRole::kEgo;
  for (const vehicles::Pose3& w : es.wheels) {
    ego.wheels.push_back({PositionOf(w), OrientationOf(w)});
  }
  ego.wheel_radius = vp.wheel_radius_m;
  ego.label = "ego";
  f.vehicles.push_back(ego);

  // the latest plan at t
  const auto p = std::upper_bound(log.plans.begin(), log.plans.end(), t + kEps,
                                  [](double v, const PlanRecord& r) { return v < r.t; });
  const planner::PlanResult* plan = p == log.plans.begin() ? nullptr : &(p - 1)->result;
  const int coop = plan ? plan->cooperating_vehicle : 0;

  // oncoming vehicles and their drivers at the latest recording instant
  const auto inst = Instants(log.vehicles);
  const int ti = InstantAt(log.vehicles, inst, t);
  const auto DriverOf = [&](int id) -> const world::DriverMemory* {
    if (ti < 0) return nullptr;
    for (std::size_t k = inst[ti].first; k < inst[ti].second; ++k) {
      if (log.vehicles[k].id == id) return &log.vehicles[k].memory;
    }
    return nullptr;
  };
  const world::DriverMemory* coop_driver = coop > 0 ? DriverOf(coop) : nullptr;

  // oncoming vehicles: interpolated between the recording instants around t
  if (ti >= 0) {
    const auto [b0, e0] = inst[ti];
    const double t0 = log.vehicles[b0].t;
    const bool has_next = ti + 1 < static_cast<int>(inst.size());
    for (std::size_t k = b0; k < e0; ++k) {
      const VehicleSample& r0 = log.vehicles[k];
      const VehicleSample* r1 = nullptr;
      if (has_next) {
        for (std::size_t q = inst[ti + 1].first; q < inst[ti + 1].second; ++q) {
          if (log.vehicles[q].id == r0.id) r1 = &log.vehicles[q];
        }
      }
      const Vec2 p0 = r0.state.position;
      render::Vehicle v;
      if (r1 != nullptr) {
        const Vec2 p1 = r1->state.position;
        const double u = std::clamp((t - t0) / (r1->t - t0), 0.0, 1.0);
        v.pose = {{p0.x + (p1.x - p0.x) * u, p0.y + (p1.y - p0.y) * u},
                  LerpAngle(r0.state.yaw, r1->state.yaw, u)};
      } else {  // leaving the road or past the last instant: carried on at its velocity
        const double dt = t - t0;
        const Vec2 vel = r0.state.velocity();
        v.pose = {{p0.x + vel.x * dt, p0.y + vel.y * dt}, r0.state.yaw};
      }
      v.length = r0.box.length;
      v.width = r0.box.width;
      v.label = "#" + std::to_string(r0.id);
      if (const world::DriverMemory* d = DriverOf(r0.id)) {
        if (d->decision == world::Decision::kYield) v.role = render::VehicleRole::kYielding;
        if (d->decision == world::Decision::kPreempt) v.role = render::VehicleRole::kPreempting;
      }
      if (plan != nullptr && plan->PredictsYield(r0.id)) v.role = render::VehicleRole::kCooperating;
      f.vehicles.push_back(v);
    }
  }

  if (plan != nullptr) {
    f.planned_path.push_back(es.state.position);
    for (const TrajectoryPoint& q : plan->trajectory.points) {
      if (q.t > t + kEps) f.planned_path.push_back(q.position);
    }
    if (f.planned_path.size() < 2) f.planned_path.clear();
    for (const planner::CandidateRecord& c : plan->candidates) {
      for (const Vec2& q : c.conflict_points) f.conflict_points.push_back({q, 0.35, {}});
    }
  }

  // the HUD: time, speed, decision, the cooperating vehicle's a_c against H (paper eq. 4)
  f.hud.time = t;
  f.hud.ego_speed = es.state.speed;
  if (plan != nullptr) {
    f.hud.decision = std::string(planner::ToString(plan->decision));
    if (coop > 0) f.hud.decision += ", #" + std::to_string(coop) + " predicted to yield";
    if (coop_driver != nullptr && std::isfinite(coop_driver->a_c)) {
      f.hud.a_c = coop_driver->a_c;
      f.hud.threshold_h = log.scenario.planner.icmp.threshold_h_mps2;
    }
    if (!plan->also_yielding.empty()) {
      f.hud.lines.push_back("also predicted to yield: " + Ids(plan->also_yielding));
    }
    if (!plan->predicted_preempt.empty()) {
      f.hud.lines.push_back("predicted to go first: " + Ids(plan->predicted_preempt));
    }
    std::string msg = log.scenario.planner.name + ": " + plan->message;
    if (msg.size() > 56) msg = msg.substr(0, 53) + "...";
    f.hud.lines.push_back(msg);
    f.hud.lines.push_back("amber cooperating · green yielding · red preempting");
  }
  f.signal_heads = SignalHeads(intersection, log.scenario.signal, t);
  SignalHud(log.scenario.signal, t, f.hud);
  return f;
}

}  // namespace

std::vector<render::FrameScene> ToFrameScenes(const RunLog& log, double fps) {
  if (log.ego.empty()) return {};
  const double end = log.ego.back().state.t;
  const int n = static_cast<int>(std::floor(end * fps + kEps)) + 1;
  std::vector<render::FrameScene> frames;
  frames.reserve(n);
  const world::Intersection intersection = sim::MakeIntersection(log.scenario);
  for (int k = 0; k < n; ++k) frames.push_back(Frame(log, k / fps, intersection));
  return frames;
}

}  // namespace turnlab::replay
