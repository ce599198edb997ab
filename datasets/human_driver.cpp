#include "datasets/human_driver.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/bezier.h"
#include "planner/cooperation.h"
#include "planner/path_speed_profile.h"
#include "world/driver_model.h"

namespace turnlab::datasets {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kHardDecel = 4.0;          // [m/s^2] braking of an abort before the first lane
constexpr double kOncomingHardDecel = 6.0;  // [m/s^2] hardest braking credited to an oncoming car
constexpr double kStill = 0.1;              // [m/s] below this a vehicle counts as standing
constexpr double kStopShort = 0.3;          // [m] footprint short of a lane after an abort
constexpr double kBrakeLag = 0.2;           // [s] before braking takes hold
constexpr double kLongestReaction = 1.5;    // [s] oncoming drivers' longest reaction time
constexpr double kHurryAccel = 3.0;         // [m/s^2] when it cannot stop short of a threat
constexpr double kHurryLateral = 1.0;       // [m/s^2] extra lateral acceleration it then accepts
constexpr double kHurrySpeed = 10.0;        // [m/s]
constexpr double kSpeedingUp = 0.2;         // [m/s^2] an oncoming car accelerating this hard
constexpr double kOverlapMargin = 0.3;  // [s] a vehicle arriving this soon after the driver left
                                        // its lane still threatens it

double ClampedNormal(RandomStream& rng, double mean, double sd, double lo, double hi) {
  const double x = rng.Normal(mean, sd);
  return std::clamp(x, std::max(lo, mean - 2.5 * sd), std::min(hi, mean + 2.5 * sd));
}

// First time [s, absolute] at which `traj` reaches station s, linearly interpolated between
// samples; infinity if it never does within its horizon.
double TimeAtStation(const Trajectory& traj, double s) {
  const auto& p = traj.points;
  if (p.empty()) return kInf;
  if (p.front().s >= s) return p.front().t;
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (p[i].s >= s) {
      const double ds = p[i].s - p[i - 1].s;
      const double f = ds > 1e-12 ? (s - p[i - 1].s) / ds : 1.0;
      return p[i - 1].t + f * (p[i].t - p[i - 1].t);
    }
  }
  return kInf;
}

Path Straight(const Vec2& a, const Vec2& b) {
  const int n = std::max(1, static_cast<int>(std::ceil(Distance(a, b))));
  std::vector<Vec2> v;
  for (int i = 0; i <= n; ++i) v.push_back(a + (b - a) * (static_cast<double>(i) / n));
  return Path::FromPolyline(v);
}

}  // namespace

std::vector<std::string> HumanDriverParams::Validate() const {
  std::vector<std::string> errors = ValidateFields(*this);
  if (arm_scale_min > arm_scale_max) {
    errors.push_back("arm_scale_min = " + std::to_string(arm_scale_min) +
                     ": expected at most arm_scale_max (" + std::to_string(arm_scale_max) + ")");
  }
  return errors;
}

HumanTraits DrawHumanTraits(const HumanDriverParams& p, RandomStream& rng) {
  HumanTraits t;
  t.threshold_h = ClampedNormal(rng, p.threshold_h_mps2, p.threshold_h_sd_mps2, -5.0, 5.0);
  t.delay_threshold = ClampedNormal(rng, p.delay_threshold_s, p.delay_threshold_sd_s, 0.0, 1e9);
  t.follow_gap = ClampedNormal(rng, p.follow_gap_s, p.follow_gap_sd_s, 0.3, 1e9);
  t.turn_in_offset = ClampedNormal(rng, 0.0, p.turn_in_offset_sd_m, -kInf, kInf);
  t.turn_out_offset = ClampedNormal(rng, 0.0, p.turn_out_offset_sd_m, -kInf, kInf);
  t.arm_in = rng.Uniform(p.arm_scale_min, p.arm_scale_max);
  t.arm_out = rng.Uniform(p.arm_scale_min, p.arm_scale_max);
  t.hold_margin = ClampedNormal(rng, p.hold_margin_m, p.hold_margin_sd_m, 0.2, 3.0);
  t.turn_speed = ClampedNormal(rng, p.turn_speed_mps, p.turn_speed_sd_mps, 3.0, 15.0);
  t.accel = ClampedNormal(rng, p.accel_mps2, p.accel_sd_mps2, 0.5, 4.0);
  t.decel = ClampedNormal(rng, p.decel_mps2, p.decel_sd_mps2, 1.0, 4.0);
  t.lateral_accel = ClampedNormal(rng, p.lateral_accel_mps2, p.lateral_accel_sd_mps2, 1.0, 5.0);
  return t;
}

Path HumanPath(const world::Intersection& intersection, const HumanTraits& traits) {
  const auto& ip = intersection.params();
  const double box = intersection.box_half();
  const Vec2 start{intersection.ego_lane_x(),
                   -(intersection.stop_line_distance() + ip.approach_length_m)};
  const Vec2 turn_in{intersection.ego_lane_x(), -box + traits.turn_in_offset};
  const Vec2 turn_out{-box - traits.turn_out_offset, intersection.exit_lane_y()};
  const Vec2 end{turn_out.x - ip.exit_length_m, turn_out.y};
  const double dx = turn_in.x - turn_out.x;  // east-west span of the turn
  const double dy = turn_out.y - turn_in.y;  // north-south span
  // quintic Bezier, P_1 and P_2 on the approach heading, P_3 and P_4 on the exit heading: zero
  // curvature at both ends; arm lengths as the nominal turn's (0.28, 0.56) times the traits
  BezierCurve turn{{turn_in, turn_in + Vec2{0.0, 0.28 * traits.arm_in * dy},
                    turn_in + Vec2{0.0, 0.56 * traits.arm_in * dy},
                    turn_out + Vec2{0.56 * traits.arm_out * dx, 0.0},
                    turn_out + Vec2{0.28 * traits.arm_out * dx, 0.0}, turn_out}};
  Path path = Straight(start, turn_in);
  path.Append(turn.ToPath(400));
  path.Append(Straight(turn_out, end));
  return path;
}

std::vector<HumanCrossing> SweepCrossings(const world::Intersection& intersection, const Path& path,
                                          const VehicleBox& box, double rear) {
  std::vector<HumanCrossing> out;
  const double w = intersection.params().lane_width_m;
  for (const world::OncomingLane& lane : intersection.oncoming_lanes()) {
    HumanCrossing c;
    c.lane = lane.index;
    const double x_lo = lane.center_x - w / 2.0, x_hi = lane.center_x + w / 2.0;
    double y_min = kInf, y_max = -kInf, s_in = -1.0, s_out = -1.0;
    constexpr double ds = 0.05;
    for (double s = 0.0; s <= path.length(); s += ds) {
      const PathPoint p = path.At(s);
      double cx_lo = kInf, cx_hi = -kInf, cy_lo = kInf, cy_hi = -kInf;
      for (const Vec2& q : world::Intersection::Footprint({p.position, p.heading}, box, rear)) {
        cx_lo = std::min(cx_lo, q.x);
        cx_hi = std::max(cx_hi, q.x);
        cy_lo = std::min(cy_lo, q.y);
        cy_hi = std::max(cy_hi, q.y);
      }
      if (cx_hi >= x_lo && cx_lo <= x_hi) {
        if (s_in < 0.0) s_in = s;
        s_out = s;
        y_min = std::min(y_min, cy_lo);
        y_max = std::max(y_max, cy_hi);
      }
    }
    const double cross = FirstCrossing(path, {lane.center_x, 0.0}, {1.0, 0.0});
    if (s_in < 0.0 || cross < 0.0) throw std::logic_error("human path misses an oncoming lane");
    c.ego_in_s = s_in;
    c.ego_out_s = s_out + ds;
    c.ego_cross_s = cross;
    c.zone_in_s = lane.StationOf({lane.center_x, y_max});
    c.zone_out_s = lane.StationOf({lane.center_x, y_min});
    c.cross_s = lane.StationOf(path.PositionAt(cross));
    out.push_back(c);
  }
  return out;
}

HumanDriver::HumanDriver(const world::Intersection& intersection, const HumanDriverParams& params,
                         const HumanTraits& traits, const VehicleBox& ego_box,
                         double rear_overhang_m)
    : intersection_(intersection),
      params_(params),
      traits_(traits),
      path_(HumanPath(intersection, traits)),
      crossings_(SweepCrossings(intersection, path_, ego_box, rear_overhang_m)) {
  if (const auto errors = params.Validate(); !errors.empty()) {
    throw std::invalid_argument("invalid human driver parameters: " + errors.front());
  }
  first_in_s_ = kInf;
  for (const auto& c : crossings_) first_in_s_ = std::min(first_in_s_, c.ego_in_s);
  hold_s_ = first_in_s_ - traits.hold_margin;
  stop_s_ = hold_s_;
}

int HumanDriver::ThreatenedLane(const planner::PlanningSnapshot& snapshot, const Trajectory& go,
                                double s, int* vehicle, bool* hurry) const {
  *hurry = false;
  const double v = std::max(snapshot.ego.speed, 0.0);
  const double stop_distance = v * kBrakeLag + v * v / (2.0 * kHardDecel);
  const bool after_reaction = snapshot.t - commit_time_ >= kLongestReaction;
  int threatened = -1;
  double threatened_in = kInf;
  for (const planner::OncomingObservation& o : snapshot.vehicles) {
    if (o.lane < 0 || o.lane >= static_cast<int>(crossings_.size())) continue;
    const HumanCrossing& c = crossings_[o.lane];
    if (s >= c.ego_out_s) continue;  // left that lane
    const bool can_stop = s + stop_distance <= c.ego_in_s - kStopShort;
    if (can_stop && c.ego_in_s >= threatened_in) continue;  // a nearer lane is threatened
    const double rear = o.s - o.box.length;
    const double d_entry = c.zone_in_s - o.s;
    const double speed = std::max(o.state.speed, 0.0);
    if (rear > c.zone_out_s || d_entry <= 0.0 || speed < kStill) continue;
    const double t_in = TimeAtStation(go, c.ego_in_s) - snapshot.t;
    const double t_out = TimeAtStation(go, c.ego_out_s) - snapshot.t;
    const double t_clear = (c.zone_out_s - rear) / speed;
    if (t_clear + 0.5 * traits_.follow_gap <= t_in) continue;  // it passes in front in time
    const double t_arrive = world::TimeToTravel(d_entry, speed, o.state.accel, 20.0);
    const bool cannot_stop =
        speed * kBrakeLag + speed * speed / (2.0 * kOncomingHardDecel) >= d_entry;
    const bool speeding_up = o.state.accel > kSpeedingUp;  // plainly not yielding
    if (t_arrive < t_out + kOverlapMargin && (after_reaction || cannot_stop || speeding_up)) {
      if (!can_stop) {
        *hurry = true;  // too late to stop short: clear the lane as fast as it dares
        continue;
      }
      threatened = o.lane;
      threatened_in = c.ego_in_s;
      *vehicle = o.id;
    }
  }
  return threatened;
}

HumanDriver::GapVerdict HumanDriver::JudgeGaps(const planner::PlanningSnapshot& snapshot,
                                               const Trajectory& go, double s) const {
  const double t0 = snapshot.t;
  const double h = traits_.threshold_h - (intends_go_ ? params_.hysteresis_accel_mps2 : 0.0);
  const double delta = traits_.delay_threshold + (intends_go_ ? params_.hysteresis_delay_s : 0.0);
  for (const planner::OncomingObservation& v : snapshot.vehicles) {
    if (v.lane < 0 || v.lane >= static_cast<int>(crossings_.size())) continue;
    const HumanCrossing& c = crossings_[v.lane];
    // the driver is in this lane already (stopped short of a later one): its vehicles brake for
    // it, so only the lanes ahead decide
    if (s >= c.ego_in_s) continue;
    const double rear = v.s - v.box.length;
    if (rear > c.zone_out_s) continue;  // the vehicle has cleared the driver's path
    const double speed = std::max(v.state.speed, 0.0);
    const double t_in = TimeAtStation(go, c.ego_in_s) - t0;
    const double t_cross = TimeAtStation(go, c.ego_cross_s) - t0;
    const double t_out = TimeAtStation(go, c.ego_out_s) - t0;
    const std::string who =
        "vehicle " + std::to_string(v.id) + " (lane " + std::to_string(v.lane) + "): ";

    // behind it: its rear leaves the driver's path early enough at its current speed
    const double t_clear = speed > kStill ? (c.zone_out_s - rear) / speed : kInf;
    if (t_clear + traits_.follow_gap <= t_in) continue;

    // ahead of it
    const double d = c.cross_s - v.s;  // [m] to the driver's crossing of its lane centreline
    if (d <= 0.0) return {false, who + "in the driver's path"};
    if (!std::isfinite(t_cross) || t_cross <= 0.0) return {false, who + "crossing not reachable"};
    const double d_entry = std::max(c.zone_in_s - v.s, 0.0);
    const double t_arrive = speed > kStill ? d_entry / speed : kInf;
    if (t_arrive >= t_out + params_.safety_time_s) continue;  // it arrives after the driver left
    // it must yield: only with room to react and stop before the driver's path
    const double room =
        speed * params_.oncoming_reaction_s + speed * speed / (2.0 * params_.yield_max_decel_mps2);
    if (d_entry < room) return {false, who + "no room to yield"};
    // decision tree of §4.2: cooperative acceleration (eq. 3, physical branch) against H_i ...
    const double a_c = planner::PhysicalCooperativeAcceleration(d, speed, t_cross);
    if (a_c > h) continue;
    // ... else the yield delay against delta_i, with a deceleration the vehicle can accept
    const double t_free = t_out + params_.safety_time_s;
    const double delay = std::max(0.0, t_free - t_arrive);
    if (delay < delta) {
      const double a_need =
          d_entry > 0.0 ? planner::PhysicalCooperativeAcceleration(d_entry, speed, t_free) : -kInf;
      if (-a_need <= params_.yield_max_decel_mps2) continue;
    }
    return {false,
            who + "a_c " + std::to_string(a_c) + " <= H and delay " + std::to_string(delay) + " s"};
  }
  return {};
}

planner::PlanResult HumanDriver::Plan(const planner::PlanningSnapshot& snapshot) {
  const double s = station_.Update(path_, snapshot.ego.position);
  const double v = std::max(snapshot.ego.speed, 0.0);
  const planner::PathSpeedLimits limits{traits_.turn_speed, traits_.lateral_accel, traits_.accel,
                                        traits_.decel};
  Trajectory go = planner::FastestAlongPath(path_, s, v, limits, snapshot.t, params_.horizon_s);
  planner::PlanResult result;
  planner::CandidateRecord record;
  if (committed_) {
    int vehicle = 0;
    bool hurry = false;
    const int lane = ThreatenedLane(snapshot, go, s, &vehicle, &hurry);
    hurry_ = hurry_ || hurry;
    if (lane >= 0) {
      committed_ = false;
      hurry_ = false;
      stop_s_ = crossings_[lane].ego_in_s - kStopShort;
      intends_go_ = false;
      planner::PathSpeedLimits hard = limits;
      hard.decel = kHardDecel;
      result.decision = planner::PlanDecision::kYield;
      result.trajectory =
          planner::FastestAlongPath(path_, s, v, hard, snapshot.t, params_.horizon_s, stop_s_);
      result.message = "abort";
      record.vehicle_id = vehicle;
      record.lane = lane;
      record.reason = "vehicle " + std::to_string(vehicle) + " does not yield";
      result.candidates.push_back(record);
      return result;
    }
  }
  if (committed_) {
    result.decision = planner::PlanDecision::kGo;
    result.trajectory = std::move(go);
    result.message = "committed";
    if (hurry_) {
      planner::PathSpeedLimits fast = limits;
      fast.max_speed = std::max(limits.max_speed, kHurrySpeed);
      fast.accel = std::max(limits.accel, kHurryAccel);
      fast.max_lateral_accel = limits.max_lateral_accel + kHurryLateral;
      result.trajectory =
          planner::FastestAlongPath(path_, s, v, fast, snapshot.t, params_.horizon_s);
      result.message = "committed, hurrying";
    }
    return result;
  }

  const GapVerdict verdict = JudgeGaps(snapshot, go, s);
  intends_go_ = verdict.accept;
  if (verdict.accept) {
    // commit once it could no longer stop comfortably where it waits
    const double to_hold = stop_s_ - s;
    const bool commit = to_hold <= 0.5 || v * v / (2.0 * traits_.decel) >= to_hold - 1.0;
    committed_ = commit;
    if (commit) commit_time_ = snapshot.t;
    result.decision = planner::PlanDecision::kGo;
    result.trajectory = std::move(go);
    result.message = commit ? "commit" : "go";
  } else {
    result.decision = planner::PlanDecision::kYield;
    result.trajectory =
        planner::FastestAlongPath(path_, s, v, limits, snapshot.t, params_.horizon_s,
                                  std::max(stop_s_, s + v * v / (2.0 * kHardDecel)));
    result.message = "wait";
  }
  record.feasible = verdict.accept;
  record.reason = verdict.reason;
  result.candidates.push_back(record);
  return result;
}

}  // namespace turnlab::datasets
