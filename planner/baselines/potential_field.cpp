#include "planner/baselines/potential_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "common/format.h"
#include "planner/path_speed_profile.h"
#include "planner/ttc.h"

namespace turnlab::planner {

double PotentialFieldOptions::RolloutSteps() const {
  const double jerks = std::floor((limits.jerk_max - limits.jerk_min) / jerk_step_mps3 + 1e-9) + 1;
  return std::ceil(horizon_s / step_s - 1e-9) * jerks;
}

std::vector<std::string> PotentialFieldOptions::Validate() const {
  std::vector<std::string> errors = ValidateFields(*this);
  if (errors.empty() && RolloutSteps() > kMaxRolloutSteps) {
    errors.push_back("step_s = " + FormatG(step_s, 6) +
                     ": horizon_s / step_s x jerks of the grid = " + FormatG(RolloutSteps(), 6) +
                     " rollout steps per cycle; expected at most " + FormatG(kMaxRolloutSteps, 6) +
                     ", as a cycle's time grows with them (a longer step_s or jerk_step_mps3, or "
                     "a shorter horizon_s)");
  }
  return errors;
}
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEnvelopeDs = 0.25;  // [m] station step of the speed envelope
constexpr int kSubsteps = 10;         // integration substeps per rollout step

// distance [m] to a standstill from (v, a) braking with the strongest jerk into a_min
double StoppingDistance(double v, double a, const SpeedLimits& lim) {
  constexpr double h = 0.01;
  double d = 0.0;
  for (int i = 0; i < 20000 && v > 0.0; ++i) {
    const double a1 = std::max(a + lim.jerk_min * h, lim.a_min);
    const double v1 = v + 0.5 * (a + a1) * h;
    d += v1 <= 0.0 ? 0.5 * v * h : v * h + h * h * (2.0 * a + a1) / 6.0;
    v = v1;
    a = a1;
  }
  return d;
}

}  // namespace

double VehicleField(const PotentialFieldOptions& o, const Vec2& x, const Vec2& center, double yaw,
                    double speed, double width, double ego_width) {
  const Vec2 d = x - center;
  const Vec2 h = Heading(yaw);
  const double xi = Dot(d, h);                // ahead of the vehicle > 0
  const double eta = -d.x * h.y + d.y * h.x;  // to its left > 0
  const double sigma_xi = xi > 0.0 ? o.sigma0_m + o.k_v_s * std::max(speed, 0.0) : o.sigma0_m;
  const double sigma_eta = 0.5 * (width + ego_width) + o.margin_m;
  return o.amplitude * std::exp(-xi * xi / (2.0 * sigma_xi * sigma_xi) -
                                eta * eta / (2.0 * sigma_eta * sigma_eta));
}

std::vector<MotionSample> ConstantJerkRollout(double s0, double v0, double a0, double jerk,
                                              const SpeedLimits& lim, double horizon, double step) {
  const int n = std::max(1, static_cast<int>(std::lround(horizon / step)));
  const double h = step / kSubsteps;
  std::vector<MotionSample> out;
  out.reserve(n + 1);
  double s = s0, v = std::max(v0, 0.0), a = std::min(std::max(a0, lim.a_min), lim.a_max);
  if (v <= 0.0 && a < 0.0) a = 0.0;  // a standing car does not brake backwards
  out.push_back({s, v, a, jerk});
  for (int k = 1; k <= n; ++k) {
    for (int i = 0; i < kSubsteps; ++i) {
      // linear acceleration over the substep, held in [a_min, a_max]
      double a1 = std::min(std::max(a + jerk * h, lim.a_min), lim.a_max);
      double v1 = v + 0.5 * (a + a1) * h;
      if (v1 <= 0.0) {  // comes to a standstill within the substep and stands
        s += 0.5 * v * h;
        v = 0.0;
        a = 0.0;
        continue;
      }
      if (v1 >= lim.v_max) {  // at the speed bound: cruise
        s += 0.5 * (v + lim.v_max) * h;
        v = lim.v_max;
        a = std::min(a1, 0.0);
        continue;
      }
      s += v * h + h * h * (2.0 * a + a1) / 6.0;
      v = v1;
      a = a1;
    }
    // the jerk applied over the step (the commanded one unless the acceleration saturated)
    const double applied = (a - out.back().a) / step;
    out.push_back({s, v, a, std::abs(applied - jerk) < 1e-6 ? jerk : applied});
  }
  out[0].jerk = out[1].jerk;
  return out;
}

PotentialFieldPlanner::PotentialFieldPlanner(const world::Intersection& intersection,
                                             const vehicles::VehicleParams& vehicle,
                                             const PotentialFieldOptions& options)
    : intersection_(intersection), vehicle_(vehicle), options_(options) {
  if (const auto errors = ValidateFields(options_); !errors.empty()) {
    throw std::invalid_argument("pf options: " + errors.front());
  }
  if (options_.limits.jerk_min > options_.limits.jerk_max) {
    throw std::invalid_argument("pf options: limits.jerk_min above limits.jerk_max");
  }
  // speed envelope along the nominal path: the curvature speed sqrt(a_lat / |kappa|), capped at
  // v_max, braked back at the comfortable deceleration (a backward pass)
  const Path& path = intersection_.nominal_path();
  const int n = std::max(1, static_cast<int>(std::ceil(path.length() / kEnvelopeDs)));
  envelope_s_.resize(n + 1);
  envelope_v_.resize(n + 1);
  for (int i = 0; i <= n; ++i) {
    envelope_s_[i] = path.length() * i / n;
    const double kappa = std::abs(path.CurvatureAt(envelope_s_[i]));
    envelope_v_[i] =
        kappa > 1e-9 ? std::min(options_.limits.v_max, std::sqrt(options_.limits.a_lat_max / kappa))
                     : options_.limits.v_max;
  }
  const double ds = path.length() / n;
  for (int i = n - 1; i >= 0; --i) {
    envelope_v_[i] = std::min(envelope_v_[i], std::sqrt(envelope_v_[i + 1] * envelope_v_[i + 1] +
                                                        2.0 * options_.comfort_decel_mps2 * ds));
  }
}

double PotentialFieldPlanner::Envelope(double s) const {
  if (s <= envelope_s_.front()) return envelope_v_.front();
  if (s >= envelope_s_.back()) return envelope_v_.back();
  const double ds = envelope_s_[1] - envelope_s_[0];
  const std::size_t i = std::min(static_cast<std::size_t>(s / ds), envelope_s_.size() - 2);
  const double f = (s - envelope_s_[i]) / ds;
  return envelope_v_[i] + f * (envelope_v_[i + 1] - envelope_v_[i]);
}

std::vector<double> PotentialFieldPlanner::JerkGrid() const {
  std::vector<double> grid;
  const SpeedLimits& lim = options_.limits;
  const int n =
      static_cast<int>(std::floor((lim.jerk_max - lim.jerk_min) / options_.jerk_step_mps3 + 1e-9));
  for (int i = 0; i <= n; ++i) grid.push_back(lim.jerk_min + i * options_.jerk_step_mps3);
  return grid;
}

PlanResult PotentialFieldPlanner::Plan(const PlanningSnapshot& snap) {
  const PotentialFieldOptions& o = options_;
  const SpeedLimits& lim = o.limits;
  const Path& path = intersection_.nominal_path();
  const auto& lanes = intersection_.oncoming_lanes();
  const double s0 = station_.Update(path, snap.ego.position);
  const double v0 = std::max(snap.ego.speed, 0.0);
  // a_0 from the previous plan while the tracking error is small (as ICMP)
  double a0 = snap.ego.accel;
  if (!last_plan_.empty()) {
    const TrajectoryPoint ref = last_plan_.At(snap.t);
    if (Distance(ref.position, snap.ego.position) < o.replan_error_m) a0 = ref.accel;
  }
  const double hold = intersection_.hold_s(o.hold_margin_m);
  double first_in = kInf, last_out = -kInf;
  for (const auto& l : lanes) {
    first_in = std::min(first_in, l.ego_in_s);
    last_out = std::max(last_out, l.ego_out_s);
  }
  const bool in_zone = s0 >= first_in;
  // committed: inside a zone, past the hold point under a GO, or past it by more than a stop's
  // tracking overshoot; an uncommitted ego a little past the hold point holds where it is
  if (in_zone || (last_go_ && s0 > hold) || s0 > hold + o.commit_tolerance_m) committed_ = true;
  const double hold_here = committed_ ? hold : std::max(hold, s0);

  // constant-velocity predictions of the oncoming vehicles (footprint centres)
  struct Cv {
    Vec2 p0, vel;
    double yaw, speed, width;
  };
  std::vector<Cv> cv;
  for (const auto& v : snap.vehicles) {
    const double sp = std::max(v.state.speed, 0.0);
    cv.push_back({v.state.position, Heading(v.state.yaw) * sp, v.state.yaw, sp, v.box.width});
  }
  const double ego_w = vehicle_.width_m;
  // field of vehicle i on the ego at station pose `pose` (reference point on the path), time tau
  // after t_0: the largest over the footprint's centre and four corners (a corner enters a lane
  // well before the centre does)
  auto field_at = [&](std::size_t i, const Pose2& pose, double tau) {
    const Vec2 c = cv[i].p0 + cv[i].vel * tau;
    const Vec2 hd = Heading(pose.yaw);
    const Vec2 centre = pose.position + hd * vehicle_.center_offset_m();
    if (Distance(centre, c) > 80.0) return 0.0;  // below 1e-20 A for any sane spread
    double u = VehicleField(o, centre, c, cv[i].yaw, cv[i].speed, cv[i].width, ego_w);
    const Vec2 along = hd * (vehicle_.length_m / 2.0);
    const Vec2 across = Vec2{-hd.y, hd.x} * (vehicle_.width_m / 2.0);
    for (const Vec2& q : {centre + along + across, centre + along - across, centre - along + across,
                          centre - along - across}) {
      u = std::max(u, VehicleField(o, q, c, cv[i].yaw, cv[i].speed, cv[i].width, ego_w));
    }
    return u;
  };

  // every jerk of the grid: rollout, admissibility, cost
  struct Option {
    double jerk = 0.0;
    std::vector<MotionSample> m;
    bool ok = false;
    double cost = kInf, free_cost = kInf;  // with and without the fields
    std::string why;
  };
  std::vector<Option> options;
  for (const double j : JerkGrid()) {
    Option op;
    op.jerk = j;
    op.m = ConstantJerkRollout(s0, v0, a0, j, lim, o.horizon_s, o.step_s);
    const MotionSample& end = op.m.back();
    // lateral limit at every step, and a comfortable brake to the curvature ahead at the end
    bool ok = true;
    for (const MotionSample& m : op.m) {
      if (m.v * m.v * std::abs(path.CurvatureAt(m.s)) > lim.a_lat_max * 1.01) {
        ok = false;
        op.why = "lateral acceleration";
        break;
      }
    }
    if (ok && end.v > Envelope(end.s) + 0.05) {
      ok = false;
      op.why = "too fast for the turn ahead";
    }
    // hold rules: stop short of the hold point, or pass it and never stop in a lane
    const bool passes = committed_ || end.s > hold_here + 1e-3;
    if (ok && passes) {
      for (const MotionSample& m : op.m) {
        if ((committed_ || m.s > hold_here) && m.s < last_out && m.v < o.v_c_min_mps &&
            m.a <= 0.0) {
          ok = false;
          op.why = "would stop inside a lane";
          break;
        }
      }
    } else if (ok && end.s + StoppingDistance(end.v, end.a, lim) > hold_here + 1e-3) {
      ok = false;
      op.why = "can no longer stop at the hold point";
    }
    op.ok = ok;
    if (ok) {
      double speed_cost = 0.0, field_cost = 0.0;
      for (std::size_t k = 1; k < op.m.size(); ++k) {
        const MotionSample& m = op.m[k];
        const double e = m.v - std::min(o.desired_speed_mps, Envelope(m.s));
        speed_cost += o.w_v * e * e;
        const PathPoint p = path.At(m.s);
        for (std::size_t i = 0; i < cv.size(); ++i) {
          field_cost += field_at(i, {p.position, p.heading}, k * o.step_s);
        }
      }
      op.free_cost = speed_cost + o.w_j * j * j;
      op.cost = op.free_cost + field_cost;
    }
    options.push_back(std::move(op));
  }
  const Option* best = nullptr;
  const Option* free_best = nullptr;
  for (const Option& op : options) {
    if (!op.ok) continue;
    // ties keep the smaller |jerk| (then the lower one)
    auto better = [&](double c, double bc, const Option* b) {
      return b == nullptr || c < bc - 1e-12 ||
             (std::abs(c - bc) <= 1e-12 && std::abs(op.jerk) < std::abs(b->jerk));
    };
    if (better(op.cost, best ? best->cost : kInf, best)) best = &op;
    if (better(op.free_cost, free_best ? free_best->free_cost : kInf, free_best)) free_best = &op;
  }

  // the plan: the chosen jerk over the horizon, then time-optimal to the exit or the hold point
  PlanResult result;
  const PathSpeedLimits cont{std::min(o.desired_speed_mps, lim.v_max), lim.a_lat_max, lim.a_max,
                             o.comfort_decel_mps2};
  auto continue_after = [&](Trajectory traj, const MotionSample& end, bool go) {
    const double t_end = traj.points.empty() ? snap.t : traj.points.back().t;
    const double rest =
        std::max(o.plan_length_s - (t_end - snap.t),
                 go ? (intersection_.exit_line_s() + 5.0 - end.s) / std::max(end.v, 2.0) : 0.0);
    if (rest <= 0.0) return traj;
    const Trajectory tail =
        go ? FastestAlongPath(path, end.s, end.v, cont, t_end, std::min(rest, 60.0))
           : FastestAlongPath(path, end.s, end.v, cont, t_end, rest, std::max(hold_here, end.s));
    for (std::size_t k = 1; k < tail.points.size(); ++k) traj.points.push_back(tail.points[k]);
    return traj;
  };
  bool go = false;
  if (best != nullptr) {
    go = committed_ || best->m.back().s > hold_here + 1e-3;
    Trajectory traj;
    traj.path = path;
    for (std::size_t k = 0; k < best->m.size(); ++k) {
      const MotionSample& m = best->m[k];
      const PathPoint p = path.At(m.s);
      traj.points.push_back(
          {snap.t + k * o.step_s, m.s, p.position, p.heading, p.curvature, m.v, m.a, m.jerk});
    }
    result.trajectory = continue_after(std::move(traj), best->m.back(), go);
    result.message = "jerk " + FormatG(best->jerk, 3) + " m/s^3";
    last_jerk_ = best->jerk;
  } else {
    // no admissible jerk: the time-optimal go when committed, else the stop at the hold point
    go = committed_;
    result.trajectory =
        go ? FastestAlongPath(path, s0, v0, cont, snap.t, o.plan_length_s)
           : FastestAlongPath(path, s0, v0, cont, snap.t, o.plan_length_s, hold_here);
    result.message = go ? "no admissible jerk: continue and clear"
                        : "no admissible jerk: stop at the hold point";
    last_jerk_.reset();
  }

  // TTC emergency stop (eq. 18) on constant-velocity predictions, before the first zone only
  if (go && !committed_ && !in_zone && !snap.vehicles.empty()) {
    std::vector<VehicleBox> boxes;
    for (const auto& v : snap.vehicles) boxes.push_back(v.box);
    const double d_time = result.trajectory.TimeAtStation(intersection_.exit_line_s());
    Trajectory to_d;
    for (const TrajectoryPoint& p : result.trajectory.points) {
      if (to_d.points.size() >= 2 && p.t > d_time) break;
      to_d.points.push_back(p);
    }
    TtcOptions ttc;
    ttc.horizon_s = o.ttc_horizon_s;
    ttc.inflate_m = o.ttc_inflate_m;
    ttc.stop_below_s = o.ttc_min_s;
    const MinTtc m = MinTtcAlong(
        to_d, vehicle_.box(), vehicle_.center_offset_m(), boxes,
        [&](double t, std::vector<VehicleState>& states) {
          states.resize(boxes.size());
          for (std::size_t i = 0; i < boxes.size(); ++i) {
            const double tau = t - snap.t;
            states[i] = snap.vehicles[i].state;
            states[i].t = t;
            states[i].position = cv[i].p0 + cv[i].vel * tau;
            states[i].speed = cv[i].speed;
            states[i].accel = 0.0;
          }
        },
        ttc);
    if (m.ttc < o.ttc_min_s) {
      // at the hold point, or as soon as the brakes allow when just past it (not committed)
      const double stop_s =
          std::max(hold, std::min(s0 + v0 * v0 / (2.0 * vehicle_.max_decel_mps2), first_in - 0.05));
      result.trajectory = FastestAlongPath(path, s0, v0, cont, snap.t, o.plan_length_s, stop_s);
      result.message = "TTC emergency stop: " + FormatG(m.ttc, 3) + " s to vehicle " +
                       std::to_string(snap.vehicles[m.vehicle].id) + " at +" +
                       FormatG(m.t - snap.t, 3) + " s";
      go = false;
      last_jerk_.reset();
    }
  }
  if (go && s0 >= hold) committed_ = true;
  last_go_ = go;
  result.decision = go ? PlanDecision::kGo : PlanDecision::kYield;

  // the vehicles whose field mattered, and who is predicted to pass first
  for (std::size_t i = 0; i < snap.vehicles.size(); ++i) {
    const OncomingObservation& v = snap.vehicles[i];
    const world::OncomingLane& lane = lanes[v.lane];
    auto peak = [&](const Option* op, double& when) {
      double u = 0.0;
      if (op == nullptr) return u;
      for (std::size_t k = 1; k < op->m.size(); ++k) {
        const PathPoint p = path.At(op->m[k].s);
        const double f = field_at(i, {p.position, p.heading}, k * o.step_s);
        if (f > u) {
          u = f;
          when = k * o.step_s;
        }
      }
      return u;
    };
    double t_chosen = 0.0, t_free = 0.0;
    const double u_chosen = peak(best, t_chosen);
    const double u_free = peak(free_best, t_free);
    const double threshold = o.mattered_share * o.amplitude;
    if (u_chosen < threshold && u_free < threshold) continue;
    CandidateRecord rec;
    rec.vehicle_id = v.id;
    rec.lane = v.lane;
    const double t_enter = result.trajectory.TimeAtStation(lane.ego_in_s) - snap.t;
    const double rear = v.s - v.box.length;
    const double t_clear = rear >= lane.zone_out_s ? 0.0
                           : cv[i].speed > 0.1     ? (lane.zone_out_s - rear) / cv[i].speed
                                                   : kInf;
    rec.t_e = t_enter;
    rec.t_f = t_clear;
    rec.feasible = t_enter < t_clear;
    rec.reason = "field peak " + FormatG(u_chosen, 3) + " at +" + FormatG(t_chosen, 3) +
                 " s on the plan, " + FormatG(u_free, 3) + " at +" + FormatG(t_free, 3) +
                 " s on the field-free plan; " +
                 (rec.feasible ? "ego passes first" : "passes first");
    if (!rec.feasible && rear < lane.zone_out_s) result.predicted_preempt.push_back(v.id);
    result.candidates.push_back(rec);
  }
  last_plan_ = result.trajectory;
  return result;
}

}  // namespace turnlab::planner
