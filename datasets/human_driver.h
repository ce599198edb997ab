// A simulated human left-turn driver (planner name "human"), the source of turnlab's synthetic
// naturalistic data (datasets/naturalistic_data.h; docs/design.md, ICMP step 3). The paper's
// empirical trajectories (§4.1) are not public, so turnlab records where this driver's own path
// crosses the oncoming lanes instead.
//
// Gap decisions follow the decision tree of the paper's §4.2 (its ref. [19]) from the turner's
// side: for every oncoming vehicle that has not cleared its path, the driver computes the
// physical cooperative acceleration ã_c (eq. 3, docs/design.md, ICMP step 4) with its own expected
// arrival time T_l at its own crossing of that vehicle's lane, and goes ahead of the vehicle when
// ã_c > H_i, or when the yield delay it would impose is below δ_i; it goes behind a vehicle whose
// rear clears its path early enough; otherwise it waits at its hold point in the turning box.
// Each driver has its own H_i, δ_i, follow-up gap, path shape (turn-in and turn-out points,
// Bezier arm lengths: tighter or wider turns) and speed (desired speed, acceleration,
// deceleration, lateral-acceleration comfort), drawn once from a seeded RandomStream.
//
// Frame: the intersection's (world/intersection.h): the ego approaches heading north on the south
// leg and turns left to the west; stations s [m] are along the driver's own path.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "common/fields.h"
#include "common/path.h"
#include "common/random.h"
#include "planner/planner.h"
#include "planner/station_tracker.h"
#include "world/intersection.h"

namespace turnlab::datasets {

/// Population of human left-turn drivers: means and spreads of the per-driver traits. Normal
/// draws are clamped to mean ± 2.5 SD (and to physical bounds), uniform draws are in [min, max].
struct HumanDriverParams {
  // gap decisions (paper §4.2)
  double threshold_h_mps2 = -0.15;      // mean of H_i [m/s^2]: go ahead when ã_c > H_i
  double threshold_h_sd_mps2 = 0.08;    // spread of H_i [m/s^2]
  double delay_threshold_s = 3.39;      // mean of δ_i [s]: go ahead when the yield delay is below
  double delay_threshold_sd_s = 0.6;    // spread of δ_i [s]
  double follow_gap_s = 1.5;            // mean time [s] a vehicle's rear must clear the driver's
                                        // path before the driver enters its lane behind it
  double follow_gap_sd_s = 0.3;         // [s]
  double safety_time_s = 1.0;           // [s] t_safe after the driver has left a lane
  double yield_max_decel_mps2 = 3.0;    // [m/s^2] most deceleration the driver expects of a
                                        // vehicle it goes ahead of (delay rule and stopping room)
  double oncoming_reaction_s = 1.0;     // [s] reaction time it allows a vehicle it goes ahead of
  double hysteresis_accel_mps2 = 0.05;  // [m/s^2] an intended GO stands while ã_c > H_i - this
  double hysteresis_delay_s = 0.2;      // [s] ... or the delay < δ_i + this
  // path shape
  double turn_in_offset_sd_m = 1.5;   // [m] turn-in point along the approach around the box edge
                                      // (positive: later, a tighter turn)
  double turn_out_offset_sd_m = 1.5;  // [m] turn-out point along the exit around the box edge
                                      // (positive: further out, a wider turn)
  double arm_scale_min = 0.7;         // Bezier arm lengths relative to the nominal turn's [-]
  double arm_scale_max = 1.3;         // [-]
  double hold_margin_m = 0.8;         // [m] mean: footprint stays this short of the first lane
  double hold_margin_sd_m = 0.3;      // [m]
  // speed
  double turn_speed_mps = 7.0;         // [m/s] mean desired speed (approach and turn; the
                                       // lateral comfort caps it in the curve)
  double turn_speed_sd_mps = 1.0;      // [m/s]
  double accel_mps2 = 1.6;             // [m/s^2] mean comfortable acceleration
  double accel_sd_mps2 = 0.4;          // [m/s^2]
  double decel_mps2 = 2.0;             // [m/s^2] mean comfortable deceleration
  double decel_sd_mps2 = 0.4;          // [m/s^2]
  double lateral_accel_mps2 = 2.5;     // [m/s^2] mean lateral-acceleration comfort
  double lateral_accel_sd_mps2 = 0.4;  // [m/s^2]
  double horizon_s = 12.0;             // [s] length of every planned trajectory

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"threshold_h_mps2", "m/s^2", "mean H: go ahead when the cooperative accel exceeds",
                Range::Closed(-5.0, 5.0)},
      threshold_h_mps2);
    v(FieldInfo{"threshold_h_sd_mps2", "m/s^2", "spread of H", Range::Closed(0.0, 2.0)},
      threshold_h_sd_mps2);
    v(FieldInfo{"delay_threshold_s", "s", "mean yield-delay threshold", Range::NonNegative()},
      delay_threshold_s);
    v(FieldInfo{"delay_threshold_sd_s", "s", "spread of the delay threshold", Range::NonNegative()},
      delay_threshold_sd_s);
    v(FieldInfo{"follow_gap_s", "s", "mean time a vehicle clears before the driver enters behind",
                Range::NonNegative()},
      follow_gap_s);
    v(FieldInfo{"follow_gap_sd_s", "s", "spread of the follow-up gap", Range::NonNegative()},
      follow_gap_sd_s);
    v(FieldInfo{"safety_time_s", "s", "t_safe after the driver has left a lane",
                Range::NonNegative()},
      safety_time_s);
    v(FieldInfo{"yield_max_decel_mps2", "m/s^2", "most deceleration expected of a yielding vehicle",
                Range::Positive()},
      yield_max_decel_mps2);
    v(FieldInfo{"oncoming_reaction_s", "s", "reaction time allowed to a yielding vehicle",
                Range::NonNegative()},
      oncoming_reaction_s);
    v(FieldInfo{"hysteresis_accel_mps2", "m/s^2", "hysteresis on the cooperative accel",
                Range::NonNegative()},
      hysteresis_accel_mps2);
    v(FieldInfo{"hysteresis_delay_s", "s", "hysteresis on the yield delay", Range::NonNegative()},
      hysteresis_delay_s);
    v(FieldInfo{"turn_in_offset_sd_m", "m", "spread of the turn-in point", Range::Closed(0.0, 3.0)},
      turn_in_offset_sd_m);
    v(FieldInfo{"turn_out_offset_sd_m", "m", "spread of the turn-out point",
                Range::Closed(0.0, 3.0)},
      turn_out_offset_sd_m);
    v(FieldInfo{"arm_scale_min", "", "smallest Bezier arm scale", Range::Closed(0.3, 1.5)},
      arm_scale_min);
    v(FieldInfo{"arm_scale_max", "", "largest Bezier arm scale", Range::Closed(0.3, 1.5)},
      arm_scale_max);
    v(FieldInfo{"hold_margin_m", "m", "mean hold margin before the first lane",
                Range::Closed(0.0, 3.0)},
      hold_margin_m);
    v(FieldInfo{"hold_margin_sd_m", "m", "spread of the hold margin", Range::NonNegative()},
      hold_margin_sd_m);
    v(FieldInfo{"turn_speed_mps", "m/s", "mean turn speed", Range::Closed(2.0, 15.0)},
      turn_speed_mps);
    v(FieldInfo{"turn_speed_sd_mps", "m/s", "spread of the turn speed", Range::NonNegative()},
      turn_speed_sd_mps);
    v(FieldInfo{"accel_mps2", "m/s^2", "mean acceleration", Range::Closed(0.3, 4.0)}, accel_mps2);
    v(FieldInfo{"accel_sd_mps2", "m/s^2", "spread of the acceleration", Range::NonNegative()},
      accel_sd_mps2);
    v(FieldInfo{"decel_mps2", "m/s^2", "mean deceleration", Range::Closed(0.5, 5.0)}, decel_mps2);
    v(FieldInfo{"decel_sd_mps2", "m/s^2", "spread of the deceleration", Range::NonNegative()},
      decel_sd_mps2);
    v(FieldInfo{"lateral_accel_mps2", "m/s^2", "mean lateral-acceleration comfort",
                Range::Closed(0.5, 6.0)},
      lateral_accel_mps2);
    v(FieldInfo{"lateral_accel_sd_mps2", "m/s^2", "spread of the lateral comfort",
                Range::NonNegative()},
      lateral_accel_sd_mps2);
    v(FieldInfo{"horizon_s", "s", "planned trajectory length", Range::Closed(5.0, 60.0)},
      horizon_s);
  }
  /// Field messages plus the cross-field rule arm_scale_min <= arm_scale_max.
  std::vector<std::string> Validate() const;
};

/// One driver's own traits.
struct HumanTraits {
  double threshold_h = -0.15;     // H_i [m/s^2]
  double delay_threshold = 3.39;  // δ_i [s]
  double follow_gap = 1.5;        // [s]
  double turn_in_offset = 0.0;    // [m] positive: turns in later (tighter)
  double turn_out_offset = 0.0;   // [m] positive: joins the exit leg further out (wider)
  double arm_in = 1.0;            // scale of the Bezier arms along the approach heading [-]
  double arm_out = 1.0;           // scale of the Bezier arms along the exit heading [-]
  double hold_margin = 0.8;       // [m]
  double turn_speed = 7.0;        // [m/s]
  double accel = 1.6;             // [m/s^2]
  double decel = 2.0;             // [m/s^2]
  double lateral_accel = 2.5;     // [m/s^2]
};

/// Draws one driver's traits from the population `p` (valid). Deterministic in `rng`.
HumanTraits DrawHumanTraits(const HumanDriverParams& p, RandomStream& rng);

/// Where the driver's path crosses one oncoming lane.
struct HumanCrossing {
  int lane = 0;
  double ego_in_s = 0.0;     // [m] path station at which the footprint first touches the lane
  double ego_cross_s = 0.0;  // [m] path station of the reference point on the lane centreline
  double ego_out_s = 0.0;    // [m] path station at which the footprint has left the lane
  double zone_in_s = 0.0;    // [m] lane station where the swept footprint begins
  double zone_out_s = 0.0;   // [m] lane station where it ends
  double cross_s = 0.0;      // [m] lane station of the crossing point (the d of eq. 3 ends there)
};

/// The driver's personal path of its rear-axle reference point: the approach lane straight from
/// the nominal path's start to the turn-in point (box edge + turn_in_offset), a quintic Bezier
/// with two control points on each end's heading ray (so curvature is 0 at both ends: G2 with
/// the straights) to the turn-out point on the exit lane centreline (box edge - turn_out_offset),
/// then the exit lane straight for exit_length_m.
Path HumanPath(const world::Intersection& intersection, const HumanTraits& traits);

/// The crossings of `path` (swept with the ego footprint `box`, `rear` [m] behind the
/// reference point) with every oncoming lane, in lane order. Throws std::logic_error if the
/// path misses a lane.
std::vector<HumanCrossing> SweepCrossings(const world::Intersection& intersection, const Path& path,
                                          const VehicleBox& box, double rear);

/// The human left-turn driver (see the header comment). It never reads the traffic model: only
/// the snapshot. PlanResult::message is "commit" in the cycle it commits to its crossing,
/// "committed" after, "abort" if it gives up before its first lane, "go" while it intends to go
/// but can still stop, and "wait" otherwise. After committing it keeps watching: when a vehicle
/// it goes ahead of has not begun to yield once its reaction time has passed (or can no longer
/// stop) and will be in a lane while the driver is, the driver stops short of that lane if it
/// still can (before its first lane or between lanes) and decides again from there; when it no
/// longer can, it hurries (harder acceleration, more lateral acceleration) to clear the lanes.
class HumanDriver final : public planner::Planner {
 public:
  /// `ego_box`, `rear_overhang_m`: the ego footprint around its rear axle. The intersection must
  /// outlive the driver.
  HumanDriver(const world::Intersection& intersection, const HumanDriverParams& params,
              const HumanTraits& traits, const VehicleBox& ego_box, double rear_overhang_m);

  std::string_view name() const override { return "human"; }
  planner::PlanResult Plan(const planner::PlanningSnapshot& snapshot) override;

  const Path& path() const { return path_; }
  const HumanTraits& traits() const { return traits_; }
  const std::vector<HumanCrossing>& crossings() const { return crossings_; }
  /// Station of the hold point on path() [m].
  double hold_s() const { return hold_s_; }
  bool committed() const { return committed_; }

 private:
  struct GapVerdict {
    bool accept = true;
    std::string reason;  // the vehicle and rule that made it wait
  };
  // the decision tree of §4.2 over every vehicle not past the driver's path, for the GO motion
  GapVerdict JudgeGaps(const planner::PlanningSnapshot& snapshot, const Trajectory& go,
                       double s) const;
  // after commitment: the first lane not yet entered, in crossing order, that a vehicle will
  // occupy while the driver is in it (it does not yield after its reaction time, or can no
  // longer stop), or -1; the vehicle's id in `vehicle`; `hurry` when such a lane is one the
  // driver can no longer stop short of
  int ThreatenedLane(const planner::PlanningSnapshot& snapshot, const Trajectory& go, double s,
                     int* vehicle, bool* hurry) const;

  const world::Intersection& intersection_;
  HumanDriverParams params_;
  HumanTraits traits_;
  Path path_;
  std::vector<HumanCrossing> crossings_;
  double hold_s_ = 0.0;
  double first_in_s_ = 0.0;          // [m] path station where the footprint first touches a lane
  double stop_s_ = 0.0;              // [m] where it waits: the hold point, or short of the lane it
                                     // aborted before
  planner::StationTracker station_;  // the ego station, cycle after cycle
  bool intends_go_ = false;
  bool committed_ = false;
  bool hurry_ = false;        // a threat it cannot stop for: it clears the lanes faster
  double commit_time_ = 0.0;  // [s] of the last commitment
};

}  // namespace turnlab::datasets
