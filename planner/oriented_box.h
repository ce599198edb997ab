// An oriented rectangle in the world frame (x east, y north; yaw counter-clockwise from +x), the
// footprint used by the collision check of eq. 18 (planner/ttc.h).
#pragma once

#include <array>

#include "common/vec2.h"
#include "common/vehicle_state.h"

namespace turnlab::planner {

struct OrientedBox {
  Vec2 center;          // [m] centre of the rectangle
  double yaw = 0.0;     // [rad] direction of the length axis
  double length = 0.0;  // [m] extent along the yaw direction
  double width = 0.0;   // [m] extent across it

  Vec2 axis() const { return Heading(yaw); }          // unit vector along the length
  Vec2 normal() const { return Perp(Heading(yaw)); }  // unit vector along the width (to the left)
  /// The corners counter-clockwise: front-left, rear-left, rear-right, front-right [m].
  std::array<Vec2, 4> Corners() const {
    const Vec2 u = axis() * (0.5 * length), n = normal() * (0.5 * width);
    return {center + u + n, center - u + n, center - u - n, center + u - n};
  }
};

/// The footprint of a vehicle in state `s`: a box of `box`'s size, oriented along s.yaw, whose
/// centre lies `center_offset` [m] ahead of s.position along the heading (0 for oncoming vehicles,
/// whose reference point is the footprint centre; VehicleParams::center_offset_m() for the ego,
/// whose reference point is the rear axle).
inline OrientedBox FootprintBox(const VehicleState& s, const VehicleBox& box,
                                double center_offset = 0.0) {
  return {s.position + Heading(s.yaw) * center_offset, s.yaw, box.length, box.width};
}

}  // namespace turnlab::planner
