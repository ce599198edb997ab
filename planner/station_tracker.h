// The ego's station along a planner's reference path, cycle after cycle.
#pragma once

#include "common/path.h"
#include "common/vec2.h"

namespace turnlab::planner {

/// Projects the ego onto a path within a window around the last cycle's station ([s - 5 m,
/// s + 20 m]), so that the projection cannot jump to a far part of a path that bends back near
/// itself; the first projection searches the whole path.
class StationTracker {
 public:
  /// The station [m] of `position` on `path`, remembered for the next cycle.
  double Update(const Path& path, const Vec2& position) {
    const bool first = last_s_ < 0.0;
    last_s_ = path.Project(position, first ? -1e300 : last_s_ - kBehind_m,
                           first ? 1e300 : last_s_ + kAhead_m)
                  .s;
    return last_s_;
  }
  /// The last station [m]; negative before the first Update.
  double last() const { return last_s_; }

  static constexpr double kBehind_m = 5.0;  // [m] window behind the last station
  static constexpr double kAhead_m = 20.0;  // [m] window ahead of it

 private:
  double last_s_ = -1.0;  // [m] negative: no cycle yet
};

}  // namespace turnlab::planner
