#include "planner/ttc.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "common/format.h"

namespace turnlab::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

[[noreturn]] void Reject(const std::string& what) {
  throw std::invalid_argument("TimeToCollision: " + what);
}

void CheckBox(const OrientedBox& box, const Vec2& velocity, const char* name) {
  if (!IsFinite(box.center) || !std::isfinite(box.yaw)) {
    Reject(std::string(name) + " has a non-finite pose");
  }
  if (!(std::isfinite(box.length) && box.length > 0.0 && std::isfinite(box.width) &&
        box.width > 0.0)) {
    Reject(std::string(name) + " has size " + FormatG(box.length, 17) + " x " +
           FormatG(box.width, 17) + ", expected finite numbers > 0 [m]");
  }
  if (!IsFinite(velocity)) Reject(std::string("velocity of ") + name + " is not finite");
}

// Narrows [lo, hi] to the times at which the projections of the two boxes on one axis overlap:
// |c + s*tau| <= r, with c the centre offset and s the relative velocity along the axis and r the
// sum of the projected half-extents. Returns false when the interval becomes empty.
bool NarrowOnAxis(double c, double s, double r, double& lo, double& hi) {
  if (s == 0.0) return std::abs(c) <= r;
  double t1 = (-r - c) / s, t2 = (r - c) / s;
  if (s < 0.0) std::swap(t1, t2);
  lo = std::max(lo, t1);
  hi = std::min(hi, t2);
  return lo <= hi;
}

}  // namespace

double TimeToCollision(const OrientedBox& a, const Vec2& velocity_a, const OrientedBox& b,
                       const Vec2& velocity_b, double horizon, double inflate) {
  CheckBox(a, velocity_a, "box a");
  CheckBox(b, velocity_b, "box b");
  if (!(horizon >= 0.0))
    Reject("horizon = " + FormatG(horizon, 17) + ", expected a number >= 0 [s]");
  if (!(std::isfinite(inflate) && inflate >= 0.0)) {
    Reject("inflate = " + FormatG(inflate, 17) + ", expected a finite number >= 0 [m]");
  }
  // relative motion of b seen from a: p(tau) = p + w tau
  const Vec2 p = b.center - a.center;
  const Vec2 w = velocity_b - velocity_a;
  const Vec2 ua = a.axis(), na = a.normal(), ub = b.axis(), nb = b.normal();
  const double la = 0.5 * a.length + inflate, wa = 0.5 * a.width + inflate;
  const double lb = 0.5 * b.length + inflate, wb = 0.5 * b.width + inflate;
  // |cos| and |sin| of the angle between the boxes give all cross projections
  const double cab = std::abs(Dot(ua, ub)), sab = std::abs(Dot(ua, nb));
  double lo = 0.0, hi = horizon;
  // separating-axis test on the four edge normals, each giving an interval of overlap times
  if (!NarrowOnAxis(Dot(p, ua), Dot(w, ua), la + lb * cab + wb * sab, lo, hi)) return kInf;
  if (!NarrowOnAxis(Dot(p, na), Dot(w, na), wa + lb * sab + wb * cab, lo, hi)) return kInf;
  if (!NarrowOnAxis(Dot(p, ub), Dot(w, ub), lb + la * cab + wa * sab, lo, hi)) return kInf;
  if (!NarrowOnAxis(Dot(p, nb), Dot(w, nb), wb + la * sab + wa * cab, lo, hi)) return kInf;
  return lo;
}

double TimeToCollision(const VehicleState& a, const VehicleBox& box_a, const VehicleState& b,
                       const VehicleBox& box_b, double horizon, double inflate,
                       double center_offset_a, double center_offset_b) {
  return TimeToCollision(FootprintBox(a, box_a, center_offset_a), a.velocity(),
                         FootprintBox(b, box_b, center_offset_b), b.velocity(), horizon, inflate);
}

MinTtc MinTtcAlong(const Trajectory& ego, const VehicleBox& ego_box, double ego_center_offset,
                   const std::vector<VehicleBox>& other_boxes, const PredictedStatesFn& predict,
                   const TtcOptions& options) {
  if (ego.empty()) throw std::invalid_argument("MinTtcAlong: the ego trajectory is empty");
  if (const auto errors = ValidateFields(options, "ttc."); !errors.empty()) {
    throw std::invalid_argument("MinTtcAlong: " + errors.front());
  }
  if (!std::isfinite(ego_center_offset)) {
    throw std::invalid_argument("MinTtcAlong: ego_center_offset is not finite");
  }
  if (!predict) throw std::invalid_argument("MinTtcAlong: no prediction function");

  MinTtc result;
  const double t0 = ego.start_time(), t1 = ego.end_time();
  result.t = t0;
  std::vector<VehicleState> others;
  others.reserve(other_boxes.size());
  const int n = static_cast<int>(std::floor((t1 - t0) / options.step_s + 1e-9));
  for (int k = 0; k <= n + 1; ++k) {
    // grid points, then the plan's end when it is off the grid
    double t = t0 + k * options.step_s;
    if (k == n + 1) {
      if (t1 - (t0 + n * options.step_s) <= 1e-9) break;
      t = t1;
    }
    const TrajectoryPoint e = ego.At(t);
    const OrientedBox ego_footprint{e.position + Heading(e.yaw) * ego_center_offset, e.yaw,
                                    ego_box.length, ego_box.width};
    const Vec2 ego_velocity = Heading(e.yaw) * e.speed;
    predict(t, others);
    if (others.size() != other_boxes.size()) {
      throw std::invalid_argument("MinTtcAlong: the prediction gave " +
                                  std::to_string(others.size()) +
                                  " states at t = " + FormatG(t, 17) + " for " +
                                  std::to_string(other_boxes.size()) + " vehicles");
    }
    ++result.steps;
    for (std::size_t i = 0; i < others.size(); ++i) {
      const VehicleState& o = others[i];
      const double ttc =
          TimeToCollision(ego_footprint, ego_velocity, FootprintBox(o, other_boxes[i]),
                          o.velocity(), options.horizon_s, options.inflate_m);
      if (ttc < result.ttc) {
        result.ttc = ttc;
        result.t = t;
        result.vehicle = static_cast<int>(i);
        if (ttc == 0.0 || ttc < options.stop_below_s) return result;
      }
    }
  }
  return result;
}

}  // namespace turnlab::planner
