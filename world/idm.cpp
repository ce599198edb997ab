#include "world/idm.h"

#include <algorithm>
#include <cmath>

namespace turnlab::world {

double IdmAcceleration(double v, double v0, double gap, double leader_speed, const IdmParams& p) {
  // free-road term: a [1 - (v / v0)^delta]
  const double r = std::max(v, 0.0) / v0;
  const double free = 1.0 - (p.exponent == 4.0 ? (r * r) * (r * r) : std::pow(r, p.exponent));
  double interaction = 0.0;
  if (gap != kNoLeader) {
    if (gap <= 0.0) return -p.max_decel_mps2;
    // desired gap s* = s0 + max(0, v T + v dv / (2 sqrt(a b)))
    const double dv = v - leader_speed;
    const double s_star =
        p.min_gap_m +
        std::max(0.0, v * p.time_headway_s +
                          v * dv / (2.0 * std::sqrt(p.max_accel_mps2 * p.comfort_decel_mps2)));
    interaction = (s_star / gap) * (s_star / gap);
  }
  return std::max(-p.max_decel_mps2, p.max_accel_mps2 * (free - interaction));
}

}  // namespace turnlab::world
