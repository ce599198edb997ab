// The intended cooperative motion planner (ICMP) of the paper, §3, as read by docs/design.md,
// "ICMP planner" steps 1-11. Each 10 Hz cycle it tries the leading oncoming vehicles as
// cooperation candidates, in order of arrival. For candidate j it predicts conflict points with
// the Gaussian mixtures (§3.4), plans a quartic Bezier path through each (§3.5.1) and a quintic
// speed profile reaching it within j's cooperation time range T_p (eqs. 4-5, 16), checks
// drivability (eq. 17) and time to collision (eq. 18), and takes the cheapest feasible
// trajectory: GO, predicting that j yields (claim 1) and that the vehicles before it preempt.
// With no feasible candidate it YIELDs: a comfortable stop at the hold point, re-planned next
// cycle (claim 2).
#pragma once

#include <filesystem>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/fields.h"
#include "common/random.h"
#include "planner/drivability.h"
#include "planner/icmp/bezier_path.h"
#include "planner/icmp/gmm.h"
#include "planner/icmp/quintic_speed.h"
#include "planner/planner.h"
#include "vehicles/vehicle_params.h"
#include "world/idm.h"
#include "world/intersection.h"

namespace turnlab::planner {

/// Where conflict points come from (§3.4): the GMMs, or the nominal crossing of each lane.
enum class ConflictModel { kGmm, kNominal };

/// The path's tangent at P_c (step 5): the nominal turn's there (P_c as a point of the turn), or
/// a ray toward D (the earlier reading: a hook that made lane-0 points unreachable).
enum class PathTangent { kTurn, kTowardD };

/// The speed profile after P_c (step 6): a smoothstep ramp to exit_speed_mps (the earlier
/// reading), or the comfortable profile to D under the curvature speed limit, accelerating out
/// to max_speed_mps, which also joins the candidate profiles as a whole motion to D.
enum class SpeedToD { kRamp, kComfort };

/// Clearing (step 11). kUnchecked, the earlier reading: too close to stop comfortably before the
/// first zone, the ego continues without order and TTC checks, and inside a lane a failed
/// clearing plan falls back on the previous plan (or a stop). kChecked: not yet in a lane, the
/// ego goes only with a plan that passes every check, else brakes as hard as the car may;
/// inside a lane a failed clearing plan becomes the comfortable profile along the previous
/// plan's path (never a stop in a lane, never a stale timing).
enum class Clearing { kUnchecked, kChecked };

/// Who may yield in one plan (step 10). kSingle: the cooperating vehicle j only; every other
/// vehicle goes first (obstacle) or finds the ego gone at its current speed (later vehicle).
/// kMulti: a later vehicle in another lane that the plan does not outrun by t_PET,min may yield
/// too, when the ego passes its lane's crossing within that vehicle's own T_p (eqs. 4-5); it is
/// then predicted to yield, logged and scored like j.
enum class Cooperation { kSingle, kMulti };

struct IcmpOptions {
  // cooperation criteria (§3.3, §4.2)
  double threshold_h_mps2 = -0.15;         // H [m/s^2]
  double planning_margin_mps2 = 0.1;       // ΔH: T_e must be below T_p(H + ΔH) [m/s^2]
  int max_candidates = 5;                  // leading candidates tried (§5.4)
  double candidate_reaction_s = 1.0;       // a candidate must still stop comfortably after this [s]
  double candidate_stop_decel_mps2 = 3.0;  // "comfortably" [m/s^2]
  // conflict points (§3.4)
  ConflictModel conflict_model = ConflictModel::kGmm;
  PathTangent path_tangent = PathTangent::kTurn;
  SpeedToD speed_to_d = SpeedToD::kComfort;
  Clearing clearing = Clearing::kChecked;
  Cooperation cooperation = Cooperation::kMulti;
  std::string models;       // folder of leading.yaml and following.yaml; empty: the shipped models
  int conflict_points = 8;  // K per candidate (mean, quantiles, last P_c)
  double crossing_band_m = 4.0;  // P_c within this of the nominal crossing along the lane
  // timing and safety
  double t_pet_min_s = 1.0;          // least post-encroachment time to obstacles [s]
  double ttc_min_s = 1.5;            // TTC_min of eq. 18 [s]
  double ttc_horizon_s = 5.0;        // TTC look-ahead [s]
  double ttc_inflate_m = 0.2;        // box inflation [m]
  double t_max_s = 15.0;             // T_max: longest T_e [s]
  double v_c_min_mps = 2.0;          // never crawl through a lane [m/s]
  double max_speed_mps = 12.0;       // free speed of the comfortable profile to D [m/s]
  double legible_brake_share = 0.4;  // counting on a yield, brake ahead of curves at this share
                                     // of |a_min| (else 0.75)
  double exit_speed_mps = 8.0;       // speed the ramp after P_c reaches (speed_to_d: ramp) [m/s]
  double hold_margin_m = 0.5;        // hold short of the first conflict zone by [m]
  double approach_speed_mps = 3.5;   // yielding, roll at this speed to the hold point's stop
                                     // (0: the least-jerk stop at the hold point) [m/s]
  double min_lead_m = 4.0;           // P_c at least this far ahead of the ego [m]
  double exit_join_m = 10.0;         // the path joins the exit lane this far past the exit line [m]
  double mismatch_grace_s = 1.5;     // rolling safety starts this long after GO [s]
  double mismatch_margin_s = 0.0;    // a cooperating vehicle at P_c this soon after the ego has
                                     // cleared its lane is a mismatch [s]
  double replan_error_m = 0.5;       // a_0 from the previous plan while the tracking error is below
  // the COBYLA polish adds nothing measurable over the golden-section refinement here (see
  // docs/performance.md), so the loop leaves it off
  SpeedOptions speed = [] {
    SpeedOptions o;
    o.polish = false;
    o.time_grid = 12;
    return o;
  }();
  // the curvature-bound (NLopt) branch of the path is the cycle's largest cost: a coarser
  // constraint grid (every path is re-checked on the fine grid anyway) and a small budget
  BezierPathOptions path = [] {
    BezierPathOptions o;
    o.max_evaluations = 10;
    o.constraint_samples = 16;
    return o;
  }();
  // eq. 17 with the checker's steer and speed comparisons (a pair restarts from the planned
  // state, so position and heading alone miss steer-rate and traction excesses); the loop only
  // needs to know whether a plan passes, so it stops at the first failing pair
  DrivabilityOptions drivability = [] {
    DrivabilityOptions d;
    d.stop_at_first_failure = true;
    return d;
  }();
  world::IdmParams prediction_idm;  // the planner's assumption about car following

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"threshold_h_mps2", "m/s^2", "cooperative-acceleration threshold H",
                Range::Closed(-5.0, 5.0)},
      threshold_h_mps2);
    v(FieldInfo{"planning_margin_mps2", "m/s^2", "margin ΔH on T_p", Range::Closed(0.0, 2.0)},
      planning_margin_mps2);
    v(FieldInfo{"max_candidates", "", "cooperation candidates tried", Range::Closed(1, 20)},
      max_candidates);
    v(FieldInfo{"candidate_reaction_s", "s", "candidates must stop comfortably after this",
                Range::Closed(0.0, 3.0)},
      candidate_reaction_s);
    v(FieldInfo{"candidate_stop_decel_mps2", "m/s^2", "comfortable stop of a candidate",
                Range{0.0, 10.0, true, false}},
      candidate_stop_decel_mps2);
    VisitChoice(v,
                FieldInfo{"conflict_model",
                          "",
                          "conflict points from the GMMs or the nominal crossing",
                          Range::Any(),
                          {"gmm", "nominal"}},
                conflict_model);
    VisitChoice(v,
                FieldInfo{"path_tangent",
                          "",
                          "tangent of the path at P_c: the nominal turn's, or toward D",
                          Range::Any(),
                          {"turn", "toward_d"}},
                path_tangent);
    VisitChoice(v,
                FieldInfo{"speed_to_d",
                          "",
                          "after P_c: a ramp to exit_speed_mps, or the comfortable profile to D "
                          "up to max_speed_mps (also tried as a whole motion to D)",
                          Range::Any(),
                          {"ramp", "comfort"}},
                speed_to_d);
    VisitChoice(v,
                FieldInfo{"clearing",
                          "",
                          "unchecked: short of the zone clear without checks, in a lane fall "
                          "back on the previous plan; checked: short of the zone go only with a "
                          "checked plan, in a lane never stop",
                          Range::Any(),
                          {"unchecked", "checked"}},
                clearing);
    VisitChoice(v,
                FieldInfo{"cooperation",
                          "",
                          "single: one cooperating vehicle per plan; multi: later vehicles in "
                          "other lanes may yield too, each within its own T_p",
                          Range::Any(),
                          {"single", "multi"}},
                cooperation);
    v(FieldInfo{"models", "",
                "folder with the conflict-point models leading.yaml and following.yaml (turnlab "
                "gmm fit), relative to the scenario file; empty: the shipped models"},
      models);
    v(FieldInfo{"conflict_points", "", "conflict points per candidate", Range::Closed(1, 32)},
      conflict_points);
    v(FieldInfo{"crossing_band_m", "m", "conflict points within this of the nominal crossing",
                Range::Closed(0.0, 20.0)},
      crossing_band_m);
    v(FieldInfo{"t_pet_min_s", "s", "least post-encroachment time", Range::Closed(0.0, 10.0)},
      t_pet_min_s);
    v(FieldInfo{"ttc_min_s", "s", "least time to collision (eq. 18)", Range::Closed(0.0, 10.0)},
      ttc_min_s);
    v(FieldInfo{"ttc_horizon_s", "s", "TTC look-ahead", Range{0.0, 20.0, true, false}},
      ttc_horizon_s);
    v(FieldInfo{"ttc_inflate_m", "m", "box inflation of the TTC check", Range::Closed(0.0, 5.0)},
      ttc_inflate_m);
    v(FieldInfo{"t_max_s", "s", "longest time to the conflict point",
                Range{0.0, 60.0, true, false}},
      t_max_s);
    v(FieldInfo{"v_c_min_mps", "m/s", "least speed at the conflict point",
                Range{0.0, 10.0, true, false}},
      v_c_min_mps);
    v(FieldInfo{"max_speed_mps", "m/s", "free speed of the comfortable profile to D",
                Range{0.0, 40.0, true, false}},
      max_speed_mps);
    v(FieldInfo{"legible_brake_share", "",
                "share of |a_min| the comfortable profile brakes at ahead of a curve when the "
                "plan counts on a vehicle yielding (0.75 otherwise)",
                Range{0.0, 1.0, true, false}},
      legible_brake_share);
    v(FieldInfo{"exit_speed_mps", "m/s", "speed the ramp after the conflict point reaches",
                Range{0.0, 40.0, true, false}},
      exit_speed_mps);
    v(FieldInfo{"hold_margin_m", "m", "hold short of the first conflict zone by",
                Range::Closed(0.0, 10.0)},
      hold_margin_m);
    v(FieldInfo{"approach_speed_mps", "m/s",
                "yielding, slow to this speed and roll to the comfortable stop at the hold point "
                "(0: the least-jerk stop at the hold point)",
                Range::Closed(0.0, 10.0)},
      approach_speed_mps);
    v(FieldInfo{"min_lead_m", "m", "conflict points at least this far ahead of the ego",
                Range::Closed(0.5, 20.0)},
      min_lead_m);
    v(FieldInfo{"exit_join_m", "m", "the path joins the exit lane this far past the exit line",
                Range::Closed(0.0, 30.0)},
      exit_join_m);
    v(FieldInfo{"mismatch_grace_s", "s", "rolling safety starts this long after GO",
                Range::Closed(0.0, 10.0)},
      mismatch_grace_s);
    v(FieldInfo{"mismatch_margin_s", "s",
                "rolling safety: a cooperating vehicle reaching its conflict point this soon "
                "after the ego has cleared its lane is a mismatch",
                Range::Closed(0.0, 10.0)},
      mismatch_margin_s);
    v(FieldInfo{"replan_error_m", "m", "use the previous plan's acceleration below this error",
                Range::Closed(0.0, 10.0)},
      replan_error_m);
    v.Section("speed", "quintic speed planning (§3.5.2)", speed);
    v.Section("path", "Bezier path planning (§3.5.1)", path);
    v.Section("drivability", "drivability check (eq. 17)", drivability);
    v.Section("prediction_idm", "car following the planner assumes", prediction_idm);
  }
};

/// The two conflict-point models of §3.4 (leading and following vehicle).
struct ConflictModels {
  GaussianMixture leading;    // dims include v_l, b_l, dx, dy, v_s and the output d
  GaussianMixture following;  // adds d_f, v_f
};

/// The shipped models (assets/models/leading.yaml, following.yaml, compiled into the binary).
ConflictModels DefaultConflictModels();

/// A user's models: `dir`/leading.yaml and `dir`/following.yaml, as `turnlab gmm fit` writes them
/// (planner.icmp.models). Throws InputError naming the file, line and field of a missing
/// or malformed model (LoadGmmYaml).
ConflictModels LoadConflictModels(const std::filesystem::path& dir);

class IcmpPlanner final : public Planner {
 public:
  /// `models` may be empty mixtures when options.conflict_model is "nominal". Throws
  /// std::invalid_argument for invalid options or models without the needed dims.
  IcmpPlanner(const world::Intersection& intersection, const vehicles::VehicleParams& vehicle,
              const vehicles::ControllerParams& controller, const IcmpOptions& options,
              ConflictModels models);
  ~IcmpPlanner() override;
  std::string_view name() const override { return "icmp"; }
  PlanResult Plan(const PlanningSnapshot& snapshot) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace turnlab::planner
