// A planar pose: position [m] and yaw [rad] in the world frame.
#pragma once

#include "common/vec2.h"

namespace turnlab {

struct Pose2 {
  Vec2 position;
  double yaw = 0.0;  // [rad], counter-clockwise from +x

  Vec2 forward() const { return Heading(yaw); }
  Vec2 left() const { return Perp(Heading(yaw)); }
  /// A point given in this pose's body frame (x forward, y left), in the world frame.
  Vec2 ToWorld(const Vec2& body) const { return position + Rotate(body, yaw); }
  /// A world point in this pose's body frame.
  Vec2 ToBody(const Vec2& world) const { return Rotate(world - position, -yaw); }
};

}  // namespace turnlab
