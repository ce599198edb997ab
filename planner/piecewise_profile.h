// Speed profiles along a path made of constant-acceleration pieces: the motion of the simple
// baselines (gap acceptance) and the comfortable stop at a hold point.
#pragma once

#include <vector>

#include "common/path.h"
#include "common/trajectory.h"

namespace turnlab::planner {

/// s(t) from s0, v0 through pieces of constant acceleration; the speed never goes below zero
/// (a piece that would reverse holds the car at standstill).
class PiecewiseProfile {
 public:
  PiecewiseProfile(double s0, double v0) : s0_(s0), v0_(v0) {}
  /// Appends `duration` [s] at constant acceleration `accel` [m/s^2].
  void Add(double duration, double accel);
  /// Station, speed, acceleration at time tau [s] since the start (holding the end state).
  MotionSample At(double tau) const;
  double duration() const;

 private:
  struct Piece {
    double t0, duration, s0, v0, accel;
  };
  double s0_, v0_;
  std::vector<Piece> pieces_;
};

/// Accelerate (or brake) from v0 toward v_cruise, cruise, and brake at `decel` [m/s^2, > 0] to
/// stand at s_stop. When the stop is closer than a comfortable stop allows, brakes at the
/// deceleration the distance needs.
PiecewiseProfile StopAt(double s0, double v0, double s_stop, double v_cruise, double accel,
                        double decel);

/// Accelerate or brake from v0 to v_target at the given rates, then hold v_target.
PiecewiseProfile ReachSpeed(double s0, double v0, double v_target, double accel, double decel);

/// Samples a profile along `path` from absolute time t0 over `horizon` [s] every dt [s].
Trajectory SampleProfile(const Path& path, const PiecewiseProfile& profile, double t0,
                         double horizon, double dt = 0.1);

}  // namespace turnlab::planner
