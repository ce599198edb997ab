#include "world/driver_model.h"

#include <algorithm>
#include <cmath>

namespace turnlab::world {

DriverTraits DrawDriverTraits(const DriverParams& p, RandomStream& rng) {
  DriverTraits d;
  // draw every number in a fixed order whatever the parameters, so studies that sweep one
  // parameter keep the same underlying draws
  const double z_h = rng.Normal();
  const double z_delay = rng.Normal();
  const double u_reaction = rng.Uniform();
  const double z_perception = rng.Normal();
  const double u_compliance = rng.Uniform();
  d.threshold_h = p.threshold_h_mps2 + p.threshold_h_sd_mps2 * z_h;
  d.delay_threshold = std::max(0.0, p.delay_threshold_s + p.delay_threshold_sd_s * z_delay);
  d.reaction_time =
      p.reaction_time_min_s + (p.reaction_time_max_s - p.reaction_time_min_s) * u_reaction;
  d.perception_factor = std::exp(p.perception_error_sigma * z_perception);
  d.noncompliant = u_compliance < p.noncompliant_share;
  return d;
}

std::string_view ToString(Decision d) {
  switch (d) {
    case Decision::kNone:
      return "none";
    case Decision::kYield:
      return "yield";
    case Decision::kPreempt:
      return "preempt";
  }
  return "none";
}

void EgoHistory::Push(const EgoObservation& o) {
  obs_.push_back(o);
  while (obs_.size() > 2 && obs_.front().t < o.t - keep_s_) obs_.pop_front();
}

const EgoObservation& EgoHistory::At(double t) const {
  // observations are pushed at increasing times; find the last one with time <= t
  const auto it = std::upper_bound(obs_.begin(), obs_.end(), t,
                                   [](double v, const EgoObservation& o) { return v < o.t; });
  return it == obs_.begin() ? obs_.front() : *(it - 1);
}

double TimeToTravel(double distance, double v, double a, double v_max) {
  if (distance <= 0.0) return 0.0;
  v = std::clamp(v, 0.0, v_max);
  constexpr double kStill = 1e-3;
  if (a > 0.0 && v < v_max) {
    const double t_cap = (v_max - v) / a;
    const double d_cap = v * t_cap + 0.5 * a * t_cap * t_cap;
    if (distance <= d_cap) return 2.0 * distance / (v + std::sqrt(v * v + 2.0 * a * distance));
    return t_cap + (distance - d_cap) / v_max;
  }
  if (a < 0.0) {
    const double disc = v * v + 2.0 * a * distance;
    if (disc <= 0.0) return kInfinity;  // stops short
    return 2.0 * distance / (v + std::sqrt(disc));
  }
  return v > kStill ? distance / v : kInfinity;
}

double PhysicalCooperativeAccel(double d, double v, double t) {
  if (!std::isfinite(t) || v * t > 2.0 * d) return -v * v / (2.0 * d);
  return 2.0 * (d - v * t) / (t * t);  // eq. 3
}

}  // namespace turnlab::world
