// Drivability check of the ICMP planner (paper §3.5.3, eq. 17; docs/design.md, "ICMP planner"
// step 8). A plan is drivable when, for every adjacent pair of planned states (t_k, t_{k+1}),
//   J*_k = min over admissible u of J(S(t_{k+1}), S^(t_{k+1}; S(t_k), u))          (eq. 17)
// is within the thresholds. Times in seconds, world frame, the ego's rear-axle reference point
// (the bicycle model's), yaw counter-clockwise from +x, steer positive left.
//
// Kinematic bicycle model (KinematicBicycleChecker). S(t_k) is the planned state at t_k: its
// position, heading, speed and the steer implied by its curvature, delta_k = atan(L kappa_k)
// (clamped to |delta| <= max_steer_rad). The admissible inputs u = (a, r) are piecewise constant
// over the pair: acceleration a in [-max_decel_mps2, max_accel_mps2] and road-wheel steer rate r
// with |r| <= max_steer_rate_radps (an option, 0.5 rad/s, not the actuator's limit) and
// |delta_k + r t| <= max_steer_rad over the pair. The model is x' = v cos(yaw), y' = v sin(yaw),
// yaw' = v tan(delta) / L, v' = a (stopping at v = 0), delta' = r. J has one component per state
// variable compared at t_{k+1}: position |p^ - p| [m] and heading |yaw^ - yaw| [rad] (the paper's
// J), and, each switchable, steer |delta^ - atan(L kappa_{k+1})| [rad] and speed |v^ - v| [m/s].
// The last two are what make curvature and speed changes count: at 0.1 s spacing, position and
// heading alone miss a steer-rate excess of up to ~2 rad/s at 5 m/s and any acceleration excess
// below ~20 m/s^2, because every pair restarts from the planned state.
//
// J* is the minimax min_u max_i(e_i(u) / tol_i), so a pair passes (J* <= 1) exactly when some
// admissible input brings every component within its threshold. Solved per pair in two stages.
// Fast path: the acceleration in closed form (the minimax of the station and speed mismatches,
// both linear in a) and the steer rate reaching the planned end steer, then at most four
// projected Gauss-Newton steps on the weighted residuals (x, y, heading, steer, speed) with a
// forward-difference Jacobian; on a drivable plan the start is already near the answer and this
// ends in 0-2 steps. When the best point found has J <= 1 the pair passes (that input exists).
// Otherwise, to report the true J* of a failing pair, golden-section searches over the steer rate
// (full admissible range), then the acceleration (full range), then the steer rate again in a
// narrow bracket; each objective is quasi-convex along its coordinate (the end heading, steer
// and, over a short pair, the lateral position are monotone in r; station and speed in a) and the
// coupling between the two is weak (a moves the end heading by ~kappa dt^2 / 2 per m/s^2). The
// best point seen is kept, so the reported J* is an upper bound of the true minimum, tight to the
// search tolerances. One model evaluation is exact up to a quartic Taylor expansion of
// tan(delta_k + r t) (relative error < 1e-6 for |r| dt <= 0.05) and a three-point Gauss-Legendre
// rule for the position (yaw(t) is then a polynomial of degree 6; error < 1e-9 m at 0.1 s).
// Measured (bench/drivability_bench): ~0.2 us per passing pair, ~11 us per failing pair.
//
// Bullet model (BulletRolloutChecker): the same raycast car (vehicles::RolloutBullet) driven by
// the TrackingController along the whole plan from its first state (steer atan(L kappa_0));
// the executed state at each t_{k+1} = t_0 + (k + 1) pair_dt is compared with the plan's at that
// time (position and heading, separate thresholds: the car's tracking errors accumulate, unlike
// the kinematic pairs). Slower (a physics run), dynamics-aware: it sees tyre saturation.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "common/fields.h"
#include "common/trajectory.h"
#include "vehicles/vehicle_params.h"

namespace turnlab::planner {

/// The vehicle model of the drivability check: the kinematic bicycle (eq. 17 per pair) or a
/// rollout of the Bullet car under the tracking controller.
enum class DrivabilityModel { kKinematic, kBullet };

struct DrivabilityOptions {
  DrivabilityModel model = DrivabilityModel::kKinematic;
  double pair_dt_s = 0.1;              // [s] spacing of the compared states t_k
  double position_tol_m = 0.10;        // [m] position error threshold (kinematic)
  double heading_tol_rad = 0.02;       // [rad] heading error threshold (kinematic)
  double max_steer_rate_radps = 0.5;   // [rad/s] admissible road-wheel steer rate (kinematic)
  bool check_steer = true;             // compare the end steer with atan(L kappa_{k+1})
  double steer_tol_rad = 0.02;         // [rad] steer error threshold (kinematic)
  bool check_speed = true;             // compare the end speed with the planned speed
  double speed_tol_mps = 0.10;         // [m/s] speed error threshold (kinematic)
  bool stop_at_first_failure = false;  // return at the first failing pair (kinematic)
  // [m] position error threshold of the Bullet rollout: the TTC check's box inflation (0.2 m,
  // docs/design.md, ICMP step 9), so the executed car stays within the margin the collision check
  // assumed
  double bullet_position_tol_m = 0.20;
  // [rad] heading error threshold of the Bullet rollout: 0.2 m swing of the front bumper, 3.8 m
  // ahead of the rear axle
  double bullet_heading_tol_rad = 0.05;

  template <class V>
  void VisitFields(V&& v) {
    VisitChoice(
        v,
        FieldInfo{"model", "", "vehicle model of the check", Range::Any(), {"kinematic", "bullet"}},
        model);
    v(FieldInfo{"pair_dt_s", "s", "spacing of the compared plan states", Range{0.0, 0.5, true}},
      pair_dt_s);
    v(FieldInfo{"position_tol_m", "m", "position error threshold per pair",
                Range{0.0, 5.0, true, false}},
      position_tol_m);
    v(FieldInfo{"heading_tol_rad", "rad", "heading error threshold per pair",
                Range{0.0, 1.0, true, false}},
      heading_tol_rad);
    v(FieldInfo{"max_steer_rate_radps", "rad/s", "admissible road-wheel steer rate",
                Range{0.0, 2.0, true}},
      max_steer_rate_radps);
    v(FieldInfo{"check_steer", "", "compare the end steer with the planned curvature's"},
      check_steer);
    v(FieldInfo{"steer_tol_rad", "rad", "steer error threshold per pair",
                Range{0.0, 1.0, true, false}},
      steer_tol_rad);
    v(FieldInfo{"check_speed", "", "compare the end speed with the planned speed"}, check_speed);
    v(FieldInfo{"speed_tol_mps", "m/s", "speed error threshold per pair",
                Range{0.0, 5.0, true, false}},
      speed_tol_mps);
    v(FieldInfo{"stop_at_first_failure", "", "stop the kinematic check at the first failing pair"},
      stop_at_first_failure);
    v(FieldInfo{"bullet_position_tol_m", "m", "position error threshold of the Bullet rollout",
                Range{0.0, 5.0, true, false}},
      bullet_position_tol_m);
    v(FieldInfo{"bullet_heading_tol_rad", "rad", "heading error threshold of the Bullet rollout",
                Range{0.0, 1.0, true, false}},
      bullet_heading_tol_rad);
  }
  /// Field messages (empty when valid), plus the rule max_steer_rate_radps * pair_dt_s <= 0.1 rad
  /// that keeps the kinematic model's Taylor expansion accurate.
  std::vector<std::string> Validate() const;
};

/// Errors of one pair at its minimising input (kinematic) or of one executed state (Bullet).
struct PairError {
  double position_m = 0.0;   // [m] |p^ - p| at t_{k+1}
  double heading_rad = 0.0;  // [rad] |yaw^ - yaw|
  double steer_rad = 0.0;    // [rad] |delta^ - atan(L kappa_{k+1})| (kinematic only)
  double speed_mps = 0.0;    // [m/s] |v^ - v| (checked by the kinematic model only)
  double score = 0.0;        // [-] max of the checked errors over their thresholds (<= 1 passes)
  double accel = 0.0;        // [m/s^2] minimising acceleration (kinematic only)
  double steer_rate = 0.0;   // [rad/s] minimising steer rate (kinematic only)
};

struct DrivabilityReport {
  bool passed = false;
  std::string model;                    // "kinematic" or "bullet"
  int pairs_checked = 0;                // pairs (t_k, t_{k+1}) evaluated
  int failed_pairs = 0;                 // of those, how many fail
  int first_failed_pair = -1;           // index k of the first failing pair (-1: none)
  int worst_pair = -1;                  // index k of the pair with the largest score (-1: no pairs)
  double t_from = 0.0;                  // [s] t_k of the worst pair
  double t_to = 0.0;                    // [s] t_{k+1} of the worst pair
  PairError worst;                      // errors of the worst pair
  double worst_position_error_m = 0.0;  // [m] largest position error over the pairs
  double worst_heading_error_rad = 0.0;  // [rad] largest heading error over the pairs
  double worst_steer_error_rad = 0.0;    // [rad] largest steer error (kinematic)
  double worst_speed_error_mps = 0.0;    // [m/s] largest speed error over the pairs
  std::string message;                   // which pair failed and by how much, or the pass summary
};

/// Eq. 17 for one pair under the kinematic bicycle: the minimising input and its errors between
/// the planned state `to` and the model rolled forward from the planned state `from` over
/// to.t - from.t [s] (> 0). Uses `options` (thresholds, steer-rate limit, switches) and the
/// steering and acceleration limits of `vehicle`. Allocation-free; preconditions (finite states,
/// valid options) are the caller's (the checkers validate).
PairError MinPairError(const TrajectoryPoint& from, const TrajectoryPoint& to,
                       const vehicles::VehicleParams& vehicle, const DrivabilityOptions& options);

/// A vehicle model that checks whether a plan can be driven.
class VehicleModelChecker {
 public:
  virtual ~VehicleModelChecker() = default;
  /// The drivability report of `plan` (absolute times, states at the rear axle). A plan with
  /// fewer than two states passes with no pairs; one with a non-finite state fails with a message
  /// naming it. Throws std::invalid_argument only for input the model cannot run (the Bullet
  /// model needs a path of at least two points).
  virtual DrivabilityReport Check(const Trajectory& plan) const = 0;
  /// "kinematic" or "bullet".
  virtual std::string_view name() const = 0;
};

/// Eq. 17 per pair under the kinematic bicycle (fast; the default in the planning loop).
class KinematicBicycleChecker final : public VehicleModelChecker {
 public:
  /// Throws std::invalid_argument when `options` or `vehicle` are invalid (the message names the
  /// field, its value and the rule).
  KinematicBicycleChecker(const vehicles::VehicleParams& vehicle,
                          const DrivabilityOptions& options);
  DrivabilityReport Check(const Trajectory& plan) const override;
  std::string_view name() const override { return "kinematic"; }

 private:
  vehicles::VehicleParams vehicle_;
  DrivabilityOptions options_;
};

/// The Bullet raycast car driven by the tracking controller along the whole plan (slower;
/// dynamics-aware validation).
class BulletRolloutChecker final : public VehicleModelChecker {
 public:
  /// Throws std::invalid_argument when `options`, `vehicle` or `controller` are invalid.
  BulletRolloutChecker(const vehicles::VehicleParams& vehicle,
                       const vehicles::ControllerParams& controller,
                       const DrivabilityOptions& options);
  DrivabilityReport Check(const Trajectory& plan) const override;
  std::string_view name() const override { return "bullet"; }

 private:
  vehicles::VehicleParams vehicle_;
  vehicles::ControllerParams controller_;
  DrivabilityOptions options_;
};

/// The checker named by options.model. Throws std::invalid_argument for invalid options or
/// parameters.
std::unique_ptr<VehicleModelChecker> MakeVehicleModelChecker(
    const DrivabilityOptions& options, const vehicles::VehicleParams& vehicle,
    const vehicles::ControllerParams& controller = {});

/// One-shot form: MakeVehicleModelChecker(options, vehicle, controller)->Check(plan).
DrivabilityReport CheckDrivability(const Trajectory& plan, const vehicles::VehicleParams& vehicle,
                                   const DrivabilityOptions& options = {},
                                   const vehicles::ControllerParams& controller = {});

}  // namespace turnlab::planner
