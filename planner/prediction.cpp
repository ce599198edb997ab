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

TrafficPrediction PredictTraffic(const PlanningSnapshot& snapshot, const world::IdmParams& idm,
                                 int yielding_id, double yield_accel, double yield_until,
                                 double horizon, double dt) {
  TrafficPrediction pred;
  pred.t0 = snapshot.t;
  pred.dt = dt;
  const int n = static_cast<int>(std::ceil(horizon / dt)) + 1;
  const std::size_t m = snapshot.vehicles.size();
  pred.vehicles.resize(m);
  // order per lane, front first
  std::vector<int> order(m);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const auto& va = snapshot.vehicles[a];
    const auto& vb = snapshot.vehicles[b];
    return va.lane != vb.lane ? va.lane < vb.lane : va.s > vb.s;
  });
  std::vector<double> s(m), v(m);
  for (std::size_t i = 0; i < m; ++i) {
    const auto& o = snapshot.vehicles[i];
    pred.vehicles[i] = {o.id, o.lane, o.box, {}, {}};
    pred.vehicles[i].s.reserve(n);
    pred.vehicles[i].v.reserve(n);
    s[i] = o.s;
    v[i] = std::max(o.state.speed, 0.0);
  }
  std::vector<double> a(m);
  for (int k = 0; k < n; ++k) {
    for (std::size_t i = 0; i < m; ++i) {
      pred.vehicles[i].s.push_back(s[i]);
      pred.vehicles[i].v.push_back(v[i]);
    }
    const double t = snapshot.t + k * dt;
    for (std::size_t r = 0; r < m; ++r) {
      const int i = order[r];
      const bool has_leader =
          r > 0 && snapshot.vehicles[order[r - 1]].lane == snapshot.vehicles[i].lane;
      const int leader = has_leader ? order[r - 1] : -1;
      const double v0 = std::max(idm.desired_speed_mps, v[i]);
      a[i] = leader >= 0 ? world::IdmAcceleration(
                               v[i], v0, s[leader] - snapshot.vehicles[leader].box.length - s[i],
                               v[leader], idm)
                         : world::IdmAcceleration(v[i], v0, world::kNoLeader, 0.0, idm);
      if (snapshot.vehicles[i].id == yielding_id && t < yield_until) a[i] = yield_accel;
    }
    for (std::size_t i = 0; i < m; ++i) {
      const double vn = v[i] + a[i] * dt;
      if (vn >= 0.0) {
        s[i] += (v[i] + vn) / 2.0 * dt;
        v[i] = vn;
      } else {
        s[i] += v[i] * v[i] / (-2.0 * a[i]);
        v[i] = 0.0;
      }
    }
  }
  return pred;
}

}  // namespace turnlab::planner
