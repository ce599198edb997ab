// Collision check of the ICMP planner (paper eq. 18, docs/design.md, ICMP step 9):
// constant-velocity time to collision (TTC) of two oriented boxes, and its minimum along a
// planned ego trajectory against predicted vehicles. Times in seconds, world frame.
//
// TTC model: each box keeps its orientation and moves with its constant velocity from its
// current pose; both are inflated by a margin on every side. The TTC is the smallest
// tau in [0, horizon] at which the inflated boxes overlap (touching counts), +infinity when they
// do not within the horizon, 0 when they overlap now. It is computed exactly by the
// separating-axis theorem on the relative motion: on each of the four edge normals the
// projections overlap during one interval of tau (or always, or never); the boxes overlap exactly
// on the intersection of the four intervals.
#pragma once

#include <functional>
#include <limits>
#include <vector>

#include "common/fields.h"
#include "common/trajectory.h"
#include "common/vec2.h"
#include "common/vehicle_state.h"
#include "planner/oriented_box.h"

namespace turnlab::planner {

/// TTC [s] of boxes `a` and `b` moving at constant velocities `velocity_a`, `velocity_b` [m/s]
/// with fixed orientations, each inflated by `inflate` [m] on every side (see the header comment):
/// the smallest tau in [0, horizon] at which they overlap, 0 if they overlap now, +infinity if
/// never within `horizon` [s]. No allocation.
/// Throws std::invalid_argument on non-finite poses or velocities, non-positive box sizes,
/// negative `inflate` or `horizon` (horizon = +infinity is allowed).
double TimeToCollision(const OrientedBox& a, const Vec2& velocity_a, const OrientedBox& b,
                       const Vec2& velocity_b, double horizon = 5.0, double inflate = 0.2);

/// TTC [s] of two vehicles given by state and footprint size: each moves with velocity
/// Heading(yaw) * speed; the footprint centre lies `center_offset_*` [m] ahead of the state's
/// reference point along its heading (FootprintBox; for the ego pass
/// VehicleParams::center_offset_m(), for oncoming vehicles 0). Otherwise as above.
double TimeToCollision(const VehicleState& a, const VehicleBox& box_a, const VehicleState& b,
                       const VehicleBox& box_b, double horizon = 5.0, double inflate = 0.2,
                       double center_offset_a = 0.0, double center_offset_b = 0.0);

/// Options of the eq. 18 check along a plan.
struct TtcOptions {
  double horizon_s = 5.0;     // [s] TTC look-ahead from each plan state
  double inflate_m = 0.2;     // [m] margin added to every side of every box
  double step_s = 0.1;        // [s] spacing of the plan states t_k checked
  double stop_below_s = 0.0;  // [s] return at the first TTC below this (0: scan the whole plan)

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"horizon_s", "s", "TTC look-ahead from each plan state", Range::Positive()},
      horizon_s);
    v(FieldInfo{"inflate_m", "m", "margin added to every side of each footprint",
                Range::NonNegative()},
      inflate_m);
    v(FieldInfo{"step_s", "s", "spacing of the plan states checked", Range::Positive()}, step_s);
    v(FieldInfo{"stop_below_s", "s", "stop scanning at the first TTC below this (0: never)",
                Range::NonNegative()},
      stop_below_s);
  }
};

/// Where the smallest TTC along a plan occurs.
struct MinTtc {
  double ttc = std::numeric_limits<double>::infinity();  // [s] min over t_k and vehicles
  double t = 0.0;    // [s] plan time t_k of the minimum (the plan's start time when ttc = inf)
  int vehicle = -1;  // index of the vehicle in the prediction (-1 when ttc = inf)
  int steps = 0;     // number of plan states t_k evaluated
};

/// The other vehicles' predicted states at time t [s]: the callee fills `states` (resizing it as
/// needed; it is the same buffer on every call), one entry per vehicle, in a fixed order. The
/// reference point of these states is the footprint centre.
using PredictedStatesFn = std::function<void(double t, std::vector<VehicleState>& states)>;

/// Minimum of eq. 18's TTC_k over the plan states t_k = t_0, t_0 + step, ..., and the plan's last
/// time (t_0 and the end from `ego`), each against every vehicle of `predict(t_k)`. The ego state
/// at t_k is ego.At(t_k) (position of its reference point, yaw, speed), its footprint `ego_box`
/// centred `ego_center_offset` [m] ahead of the reference point; vehicle i's footprint is
/// `other_boxes[i]`. Ties keep the earliest t_k and the lowest index. Returns early at a TTC of 0
/// or one below options.stop_below_s.
/// Throws std::invalid_argument when `ego` is empty, options are invalid, or `predict` returns a
/// number of states different from other_boxes.size().
MinTtc MinTtcAlong(const Trajectory& ego, const VehicleBox& ego_box, double ego_center_offset,
                   const std::vector<VehicleBox>& other_boxes, const PredictedStatesFn& predict,
                   const TtcOptions& options = {});

}  // namespace turnlab::planner
