#include "world/traffic.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/angles.h"

namespace turnlab::world {
namespace {

// [m/s] below this the ego counts as standing in a lane (a driver stops before the zone for it)
constexpr double kStandingEgoMps = 1.0;

double ClampedNormal(RandomStream& rng, double mean, double sd, double lo, double hi) {
  return std::clamp(rng.Normal(mean, sd), lo, hi);
}

}  // namespace

std::vector<std::string> TrafficParams::Validate(int crossed_lanes) const {
  std::vector<std::string> errors = ValidateFields(*this);
  if (!lane_shares.empty()) {
    if (static_cast<int>(lane_shares.size()) != crossed_lanes) {
      errors.push_back("lane_shares: expected " + std::to_string(crossed_lanes) +
                       " shares (one per crossed oncoming lane), got " +
                       std::to_string(lane_shares.size()));
    }
    double sum = 0.0;
    for (const double x : lane_shares) {
      if (!std::isfinite(x) || x < 0.0) {
        errors.push_back("lane_shares: expected non-negative numbers");
        break;
      }
      sum += x;
    }
    if (std::abs(sum - 1.0) > 1e-6) {
      errors.push_back("lane_shares: expected shares summing to 1, got " + std::to_string(sum));
    }
  }
  if (flow_rate_vph > 0.0) {
    const int n = std::max(crossed_lanes, 1);
    double max_share = 1.0 / n;
    for (const double x : lane_shares) max_share = std::max(max_share, x);
    const double mean_headway = 3600.0 / (flow_rate_vph * max_share);
    if (mean_headway <= min_headway_s) {
      errors.push_back("flow_rate_vph = " + std::to_string(flow_rate_vph) +
                       ": expected a flow whose mean headway per lane (" +
                       std::to_string(mean_headway) + " s) exceeds min_headway_s (" +
                       std::to_string(min_headway_s) + " s)");
    }
  }
  if (driver.reaction_time_max_s < driver.reaction_time_min_s) {
    errors.push_back("driver.reaction_time_max_s: expected >= driver.reaction_time_min_s");
  }
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    const std::string prefix = "vehicles[" + std::to_string(i) + "].";
    for (const auto& e : ValidateFields(vehicles[i], prefix)) {
      // NaN and -1 mean "draw from the population"
      const bool drawn_nan =
          e.find(" = nan:") != std::string::npos || e.find(" = -nan:") != std::string::npos;
      if (!drawn_nan) errors.push_back(e);
    }
    if (vehicles[i].lane >= crossed_lanes) {
      errors.push_back(prefix + "lane = " + std::to_string(vehicles[i].lane) +
                       ": expected a crossed oncoming lane below " + std::to_string(crossed_lanes));
    }
  }
  return errors;
}

Traffic::Traffic(const Intersection& intersection, const TrafficParams& params,
                 const RandomStream& rng, double duration, const SignalPlan& signal,
                 double warm_up_dt)
    : intersection_(intersection), params_(params), signal_(signal) {
  const auto& lanes = intersection.oncoming_lanes();
  const int n_lanes = static_cast<int>(lanes.size());
  if (const auto errors = params.Validate(n_lanes); !errors.empty()) {
    throw std::invalid_argument("invalid traffic: " + errors.front());
  }
  const double v0_mean = params.idm.desired_speed_mps;

  struct Pending {
    OncomingVehicle v;
    double order_time;
  };
  std::vector<Pending> pending;

  // vehicles listed explicitly are on the road at t = 0
  for (std::size_t i = 0; i < params.vehicles.size(); ++i) {
    const ExplicitVehicle& e = params.vehicles[i];
    const OncomingLane& lane = lanes[e.lane];
    RandomStream r = rng.Fork("explicit/" + std::to_string(i));
    OncomingVehicle v;
    v.lane = e.lane;
    v.s = lane.stop_line_s - e.distance_to_stop_line_m;
    if (v.s < 0.0) {
      throw std::invalid_argument("vehicles[" + std::to_string(i) +
                                  "].distance_to_stop_line_m: expected at most the leg's "
                                  "approach_length_m");
    }
    v.speed = e.speed_mps;
    v.desired_speed = e.desired_speed_mps;
    v.box = {e.length_m, e.width_m};
    v.traits = DrawDriverTraits(params.driver, r);
    if (std::isfinite(e.threshold_h_mps2)) v.traits.threshold_h = e.threshold_h_mps2;
    if (std::isfinite(e.delay_threshold_s)) v.traits.delay_threshold = e.delay_threshold_s;
    if (std::isfinite(e.reaction_time_s)) v.traits.reaction_time = e.reaction_time_s;
    if (e.noncompliant >= 0) v.traits.noncompliant = e.noncompliant == 1;
    v.spawn_time = 0.0;
    // order: the vehicle furthest along the lane first, as if it had arrived earliest
    pending.push_back({v, -1e6 + (lane.length - v.s)});
  }

  // flows: shifted-exponential headways per lane, prefilled when no vehicle is listed
  const bool prefill = params.vehicles.empty();
  // with a signal the prefilled road starts one cycle early and runs alone until t = 0
  const double t_start = signal.enabled && prefill ? -signal.cycle_s : 0.0;
  if (params.flow_rate_vph > 0.0) {
    for (int l = 0; l < n_lanes; ++l) {
      const double share = params.lane_shares.empty() ? 1.0 / n_lanes : params.lane_shares[l];
      const double q = params.flow_rate_vph * share;  // [veh/h]
      if (q <= 0.0) continue;
      const double mean_headway = 3600.0 / q;
      RandomStream headways = rng.Fork("headways/lane" + std::to_string(l));
      const OncomingLane& lane = lanes[l];
      double t_arrival = prefill ? t_start - lane.length / v0_mean : 0.0;
      int k = 0;
      while (true) {
        t_arrival +=
            params.min_headway_s + headways.Exponential(mean_headway - params.min_headway_s);
        if (t_arrival >= duration) break;
        RandomStream r = rng.Fork("flow/lane" + std::to_string(l) + "/" + std::to_string(k++));
        OncomingVehicle v;
        v.lane = l;
        v.desired_speed =
            ClampedNormal(r, v0_mean, params.desired_speed_sd_mps, 0.7 * v0_mean, 1.3 * v0_mean);
        v.box = {ClampedNormal(r, params.length_mean_m, params.length_sd_m, 3.5, 6.0),
                 ClampedNormal(r, params.width_mean_m, params.width_sd_m, 1.5, 2.2)};
        v.traits = DrawDriverTraits(params.driver, r);
        v.spawn_time = std::max(t_arrival, t_start);
        v.s = 0.0;
        v.speed = v.desired_speed;
        if (t_arrival < t_start) {
          // on the road at the start, where a vehicle entering at the mean speed would be
          v.s = v0_mean * (t_start - t_arrival);
          v.speed = std::min(v.desired_speed, v0_mean);
          if (v.s - v.box.length > lane.length) continue;  // already gone
        }
        pending.push_back({v, t_arrival});
      }
    }
  }

  std::stable_sort(pending.begin(), pending.end(),
                   [](const Pending& a, const Pending& b) { return a.order_time < b.order_time; });
  lane_order_.assign(n_lanes, {});
  for (std::size_t i = 0; i < pending.size(); ++i) {
    OncomingVehicle v = pending[i].v;
    v.id = static_cast<int>(i) + 1;
    vehicles_.push_back(v);
    lane_order_[v.lane].push_back(static_cast<int>(i));
  }
  accel_scratch_.assign(vehicles_.size(), 0.0);
  if (t_start < 0.0) WarmUp(t_start, warm_up_dt);
}

void Traffic::WarmUp(double from, double dt) {
  // no ego: no perception, no footprint
  const EgoHistory none;
  const int steps = static_cast<int>(std::lround(-from / dt));
  for (int k = 0; k < steps; ++k) Step(from + k * dt, dt, none, EgoNow{});
  // the vehicles that left the road before t = 0 were never part of the run
  std::vector<OncomingVehicle> kept;
  for (const OncomingVehicle& v : vehicles_) {
    if (!v.exited) kept.push_back(v);
  }
  vehicles_ = std::move(kept);
  lane_order_.assign(lane_order_.size(), {});
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    vehicles_[i].id = static_cast<int>(i) + 1;
    lane_order_[vehicles_[i].lane].push_back(static_cast<int>(i));
  }
  accel_scratch_.assign(vehicles_.size(), 0.0);
}

void Traffic::AnswerSignal(OncomingVehicle& v, const SignalState& state) const {
  if (state.phase == SignalPhase::kGreen) {
    v.signal_intent = SignalIntent::kNone;
    return;
  }
  if (v.signal_intent != SignalIntent::kNone) return;  // decided at its first yellow step
  // the yellow rule, also on red for a driver that had no yellow (listed, or entering on red):
  // stop when the stop line is ahead and reachable at the comfortable deceleration b
  const double to_line = intersection_.oncoming_lanes()[v.lane].stop_line_s - v.s;
  const bool can_stop =
      to_line > 0.0 && v.speed * v.speed <= 2.0 * params_.idm.comfort_decel_mps2 * to_line;
  v.signal_intent = can_stop ? SignalIntent::kStop : SignalIntent::kGo;
}

double Traffic::StartUp(OncomingVehicle& v, double t, double accel) const {
  if (v.speed > 0.0 || accel <= params_.signal.startup_accel_mps2) {
    v.start_at = -1.0;
    return v.speed > 0.0 ? accel : std::min(accel, 0.0);
  }
  if (v.start_at < 0.0) v.start_at = t + params_.signal.startup_delay_s;
  return t + 1e-9 < v.start_at ? 0.0 : accel;
}

VehicleState Traffic::StateOf(const OncomingVehicle& v, double t) const {
  const OncomingLane& lane = intersection_.oncoming_lanes()[v.lane];
  VehicleState s;
  s.t = t;
  s.position = lane.PositionAt(v.s - v.box.length / 2.0);
  s.yaw = std::atan2(lane.direction.y, lane.direction.x);
  s.speed = v.speed;
  s.accel = v.accel;
  return s;
}

void Traffic::Decide(OncomingVehicle& v, double t, const EgoHistory& history) const {
  const OncomingLane& lane = intersection_.oncoming_lanes()[v.lane];
  const DriverParams& p = params_.driver;
  DriverMemory& m = v.memory;
  m.braking_for_ego = false;
  if (v.s - v.box.length > lane.zone_out_s) {  // its rear has left the conflict zone
    m.decision = Decision::kNone;
    m.interacting = false;
    return;
  }
  // perception: the ego as observed one reaction time ago
  const EgoObservation& o = history.At(t - v.traits.reaction_time);
  if (o.path_s >= lane.ego_out_s) {  // the ego has cleared this lane: interaction over
    if (m.actual == Decision::kNone) {
      m.actual = m.decision == Decision::kPreempt ? Decision::kPreempt : Decision::kYield;
      m.actual_time = t;
    }
    m.decision = Decision::kNone;
    m.interacting = false;
    m.t_l = m.t_clear_ego = 0.0;
    return;
  }
  const double f = v.traits.perception_factor;
  m.t_l = f * TimeToTravel(lane.ego_cross_s - o.path_s, o.speed, o.accel, p.ego_max_speed_mps);
  m.t_clear_ego =
      f * TimeToTravel(lane.ego_out_s - o.path_s, o.speed, o.accel, p.ego_max_speed_mps);

  // release: an ego that has stood still for release_time no longer holds anyone back
  if (std::isinf(m.t_l)) {
    if (m.infinite_since < 0.0) m.infinite_since = t;
    m.released = t - m.infinite_since >= p.release_time_s;
  } else {
    m.infinite_since = -1.0;
    m.released = false;
  }

  const double v_s = v.speed;
  const double d = lane.conflict_s - v.s;       // to the conflict point (eqs. 3-4)
  const double d_entry = lane.zone_in_s - v.s;  // to the conflict zone
  if (d > 0.0) m.a_c = PhysicalCooperativeAccel(d, v_s, m.t_l);
  if (m.committed) return;  // decision frozen

  if (d_entry > 0.0) {
    // interaction guard: react only while the ego would arrive before it has cleared + margin
    const double t_clear_self =
        v_s > 0.1 ? (lane.zone_out_s + v.box.length - v.s) / v_s : kInfinity;
    m.interacting = !m.released && m.t_l < t_clear_self + p.interaction_margin_s;
    if (!m.interacting) {
      m.decision = Decision::kNone;
    } else {
      // hysteresis only against switching away from the current intention
      double ac_margin = 0.0, delay_margin = 0.0;
      if (m.decision == Decision::kYield) {
        ac_margin = -p.hysteresis_accel_mps2;
        delay_margin = p.hysteresis_delay_s;
      } else if (m.decision == Decision::kPreempt) {
        ac_margin = p.hysteresis_accel_mps2;
        delay_margin = -p.hysteresis_delay_s;
      }
      const bool yield_by_ac = m.a_c > v.traits.threshold_h + ac_margin;
      // delay branch: the time lost by arriving at the zone after the ego cleared + t_safe
      const double t_after = m.t_clear_ego + p.safety_time_s;
      const double own_arrival = v_s > 0.1 ? d_entry / v_s : kInfinity;
      const double delay = std::max(0.0, t_after - own_arrival);
      const double a_need = PhysicalCooperativeAccel(d_entry, v_s, t_after);
      const bool yield_by_delay =
          delay < v.traits.delay_threshold + delay_margin && -a_need <= p.yield_max_decel_mps2;
      const bool yield = !v.traits.noncompliant && (yield_by_ac || yield_by_delay);
      m.decision = yield ? Decision::kYield : Decision::kPreempt;
    }
  }
  // commitment: it can no longer stop comfortably before the zone
  if (d_entry <= 0.0 || v_s * v_s / (2.0 * d_entry) > p.commit_decel_mps2) {
    m.committed = true;
    if (m.actual == Decision::kNone) {
      m.actual = m.decision == Decision::kYield ? Decision::kYield : Decision::kPreempt;
      m.actual_time = t;
    }
  }
}

Traffic::Acceleration Traffic::Accelerate(const OncomingVehicle& v, const OncomingVehicle* leader,
                                          const EgoNow& ego) const {
  const OncomingLane& lane = intersection_.oncoming_lanes()[v.lane];
  const IdmParams& idm = params_.idm;
  double a = leader != nullptr
                 ? IdmAcceleration(v.speed, v.desired_speed, leader->s - leader->box.length - v.s,
                                   leader->speed, idm)
                 : IdmAcceleration(v.speed, v.desired_speed, kNoLeader, 0.0, idm);

  // everyone brakes for a car in the lane ahead, compliant or not, without decision delay
  bool braking_for_ego = false;
  if (!ego.footprint.empty()) {
    const double half = v.box.width / 2.0 + 0.3;
    double x_lo = 1e300, x_hi = -1e300, s_lo = 1e300, s_hi = -1e300;
    for (const Vec2& c : ego.footprint) {
      x_lo = std::min(x_lo, c.x);
      x_hi = std::max(x_hi, c.x);
      const double s = lane.StationOf(c);
      s_lo = std::min(s_lo, s);
      s_hi = std::max(s_hi, s);
    }
    if (x_hi >= lane.center_x - half && x_lo <= lane.center_x + half && s_hi > v.s &&
        s_lo - v.s < 60.0) {
      const double lead_speed = std::max(0.0, Dot(ego.velocity, lane.direction));
      a = std::min(a, IdmAcceleration(v.speed, v.desired_speed, s_lo - v.s, lead_speed, idm));
      // a car (nearly) standing in the lane: still short of the conflict zone, the driver stops
      // before the zone rather than behind the car's nearest corner, for the turning car sweeps
      // through the zone to leave the lane (a car moving through it is followed as above)
      if (v.s < lane.zone_in_s && Norm(ego.velocity) < kStandingEgoMps) {
        a = std::min(a, IdmAcceleration(v.speed, v.desired_speed, lane.zone_in_s - v.s, 0.0, idm));
      }
      braking_for_ego = true;
    }
  }

  // a stop at the signal: a standing virtual leader at the stop line
  if (v.signal_intent == SignalIntent::kStop) {
    const double to_line = lane.stop_line_s - v.s;
    if (to_line > 0.0)
      a = std::min(a, IdmAcceleration(v.speed, v.desired_speed, to_line, 0.0, idm));
  }

  // yield motion: slow just enough to reach the zone entry when the ego has cleared + t_safe
  const DriverMemory& m = v.memory;
  const double d_entry = lane.zone_in_s - v.s;
  if (m.decision == Decision::kYield && d_entry > 0.0) {
    const double t_after = m.t_clear_ego + params_.driver.safety_time_s;
    a = std::min(a, PhysicalCooperativeAccel(d_entry, v.speed, t_after));
  }
  return {std::max(a, -idm.max_decel_mps2), braking_for_ego};
}

void Traffic::Step(double t, double dt, const EgoHistory& history, const EgoNow& ego) {
  const auto& lanes = intersection_.oncoming_lanes();
  // arrivals: enter at the lane start once there is room behind the last vehicle
  for (std::size_t l = 0; l < lane_order_.size(); ++l) {
    const OncomingVehicle* last = nullptr;
    for (const int idx : lane_order_[l]) {
      OncomingVehicle& v = vehicles_[idx];
      if (v.exited) continue;
      if (!v.active) {
        if (v.spawn_time > t) break;
        if (last != nullptr) {
          const double gap = last->s - last->box.length - v.s;
          if (gap < params_.idm.min_gap_m + v.speed * 1.0) break;  // wait for room
          v.speed = std::min(v.speed, last->speed + 2.0);
        }
        v.active = true;
      }
      last = &v;
    }
  }
  // decisions and accelerations from the state at t (every vehicle sees the same instant)
  const SignalState lights = signal_.StateAt(t);  // one instant for every driver
  for (auto& v : vehicles_) {
    if (v.active && !history.empty()) Decide(v, t, history);
    if (v.active && signal_.enabled) AnswerSignal(v, lights);
  }
  for (std::size_t l = 0; l < lane_order_.size(); ++l) {
    const OncomingVehicle* leader = nullptr;
    for (const int idx : lane_order_[l]) {
      OncomingVehicle& v = vehicles_[idx];
      if (!v.active) continue;
      const Acceleration a = Accelerate(v, leader, ego);
      accel_scratch_[idx] = signal_.enabled ? StartUp(v, t, a.accel) : a.accel;
      v.memory.braking_for_ego = a.braking_for_ego;
      leader = &v;
    }
  }
  // integrate (exact for constant acceleration, stopping at zero speed)
  for (std::size_t i = 0; i < vehicles_.size(); ++i) {
    OncomingVehicle& v = vehicles_[i];
    if (!v.active) continue;
    const double a = accel_scratch_[i];
    const double v_new = v.speed + a * dt;
    if (v_new >= 0.0) {
      v.s += (v.speed + v_new) / 2.0 * dt;
      v.speed = v_new;
    } else {
      v.s += v.speed * v.speed / (-2.0 * a);
      v.speed = 0.0;
    }
    v.accel = a;
    if (v.s - v.box.length > lanes[v.lane].length) {
      v.active = false;
      v.exited = true;
    }
  }
}

}  // namespace turnlab::world
