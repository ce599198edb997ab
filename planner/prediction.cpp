#include "planner/prediction.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace turnlab::planner {

VehicleState TrafficPrediction::StateAt(const world::Intersection& x, int i, double t) const {
  const PredictedVehicle& p = vehicles[i];
  const int n = static_cast<int>(p.s.size());
  const double u = std::clamp((t - t0) / dt, 0.0, static_cast<double>(n - 1));
  const int k = std::min(static_cast<int>(u), n - 2 < 0 ? 0 : n - 2);
  const double f = n > 1 ? u - k : 0.0;
  const double s = n > 1 ? p.s[k] + (p.s[k + 1] - p.s[k]) * f : p.s[0];
  const double v = n > 1 ? p.v[k] + (p.v[k + 1] - p.v[k]) * f : p.v[0];
  const world::OncomingLane& lane = x.oncoming_lanes()[p.lane];
  VehicleState st;
  st.t = t;
  st.position = lane.PositionAt(s - p.box.length / 2.0);
  st.yaw = std::atan2(lane.direction.y, lane.direction.x);
  st.speed = v;
  return st;
}

double TrafficPrediction::TimeAtStation(int i, double s) const {
  const PredictedVehicle& p = vehicles[i];
  if (p.s.empty()) return std::numeric_limits<double>::infinity();
  if (p.s[0] >= s) return t0;
  for (std::size_t k = 1; k < p.s.size(); ++k) {
    if (p.s[k] >= s) {
      const double f = (s - p.s[k - 1]) / std::max(p.s[k] - p.s[k - 1], 1e-12);
      return t0 + (static_cast<double>(k - 1) + f) * dt;
    }
  }
  return std::numeric_limits<double>::infinity();
}

namespace {

// The vehicles by lane, front first: the order in which the prediction steps them.
std::vector<int> LaneOrder(const PlanningSnapshot& snapshot) {
  std::vector<int> order(snapshot.vehicles.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const auto& va = snapshot.vehicles[a];
    const auto& vb = snapshot.vehicles[b];
    return va.lane != vb.lane ? va.lane < vb.lane : va.s > vb.s;
  });
  return order;
}

// Predicts the vehicles order[begin..end) into `pred` (their samples empty, pred.t0 and pred.dt
// set) over n samples, each by the IDM behind its leader; the leader of order[begin], when it
// shares its lane, is read from `pred`, already predicted.
void PredictRange(const PlanningSnapshot& snapshot, const world::IdmParams& idm,
                  const std::vector<int>& order, std::size_t begin, std::size_t end,
                  int yielding_id, double yield_accel, double yield_until, int n,
                  TrafficPrediction& pred) {
  const auto& vs = snapshot.vehicles;
  std::vector<double> s(vs.size()), v(vs.size()), a(vs.size());
  for (std::size_t r = begin; r < end; ++r) {
    const int i = order[r];
    pred.vehicles[i].s.reserve(n);
    pred.vehicles[i].v.reserve(n);
    s[i] = vs[i].s;
    v[i] = std::max(vs[i].state.speed, 0.0);
  }
  for (int k = 0; k < n; ++k) {
    for (std::size_t r = begin; r < end; ++r) {
      pred.vehicles[order[r]].s.push_back(s[order[r]]);
      pred.vehicles[order[r]].v.push_back(v[order[r]]);
    }
    const double t = snapshot.t + k * pred.dt;
    for (std::size_t r = begin; r < end; ++r) {
      const int i = order[r];
      const int leader = r > 0 && vs[order[r - 1]].lane == vs[i].lane ? order[r - 1] : -1;
      const double v0 = std::max(idm.desired_speed_mps, v[i]);
      if (leader >= 0) {
        const bool ahead = r == begin;  // the leader was predicted before
        const double s_l = ahead ? pred.vehicles[leader].s[k] : s[leader];
        const double v_l = ahead ? pred.vehicles[leader].v[k] : v[leader];
        a[i] = world::IdmAcceleration(v[i], v0, s_l - vs[leader].box.length - s[i], v_l, idm);
      } else {
        a[i] = world::IdmAcceleration(v[i], v0, world::kNoLeader, 0.0, idm);
      }
      if (vs[i].id == yielding_id && t < yield_until) a[i] = yield_accel;
    }
    for (std::size_t r = begin; r < end; ++r) {
      const int i = order[r];
      const double vn = v[i] + a[i] * pred.dt;
      if (vn >= 0.0) {
        s[i] += (v[i] + vn) / 2.0 * pred.dt;
        v[i] = vn;
      } else {
        s[i] += v[i] * v[i] / (-2.0 * a[i]);
        v[i] = 0.0;
      }
    }
  }
}

}  // namespace

TrafficPrediction PredictTraffic(const PlanningSnapshot& snapshot, const world::IdmParams& idm,
                                 int yielding_id, double yield_accel, double yield_until,
                                 double horizon, double dt) {
  TrafficPrediction pred;
  pred.t0 = snapshot.t;
  pred.dt = dt;
  const int n = static_cast<int>(std::ceil(horizon / dt)) + 1;
  pred.vehicles.resize(snapshot.vehicles.size());
  for (std::size_t i = 0; i < snapshot.vehicles.size(); ++i) {
    const auto& o = snapshot.vehicles[i];
    pred.vehicles[i] = {o.id, o.lane, o.box, {}, {}};
  }
  const std::vector<int> order = LaneOrder(snapshot);
  PredictRange(snapshot, idm, order, 0, order.size(), yielding_id, yield_accel, yield_until, n,
               pred);
  return pred;
}

TrafficPrediction WithYielding(const TrafficPrediction& base, const PlanningSnapshot& snapshot,
                               const world::IdmParams& idm, int yielding_id, double yield_accel,
                               double yield_until) {
  TrafficPrediction pred = base;
  const std::vector<int> order = LaneOrder(snapshot);
  const auto& vs = snapshot.vehicles;
  std::size_t begin = 0;
  while (begin < order.size() && vs[order[begin]].id != yielding_id) ++begin;
  if (begin == order.size()) return pred;  // not in the snapshot: no one yields
  std::size_t end = begin + 1;
  while (end < order.size() && vs[order[end]].lane == vs[order[begin]].lane) ++end;
  for (std::size_t r = begin; r < end; ++r) {
    pred.vehicles[order[r]].s.clear();
    pred.vehicles[order[r]].v.clear();
  }
  PredictRange(snapshot, idm, order, begin, end, yielding_id, yield_accel, yield_until,
               base.steps(), pred);
  return pred;
}

}  // namespace turnlab::planner
