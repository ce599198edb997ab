// Tracking error of the executed (Bullet) ego against its plans, per phase of the turn, and the
// agreement of the two drivability models on the run's plans (issue #6; docs/tracking.md).
//
// What is compared. At every planning instant t_k of a run but the first (10 Hz by default), the
// executed rear-axle state at t_k is compared with the state prescribed for t_k by the plan that
// drove the car up to t_k: the latest plan made strictly before t_k (usually at t_{k-1}; when the
// planner keeps a plan, the same trajectory several cycles on). The plan made at t_k itself is not
// used: it starts from the measured state, so it would measure nothing. Each sample is therefore
// the error the car built up over one planning period while following a plan, the executed
// counterpart of one pair of the kinematic drivability check (eq. 17, pair spacing 0.1 s).
//
// Sign convention (the one of vehicles::TrackingErrors and of ego.csv err_*), in the frame of the
// planned state (heading h, left normal n):
//   lateral      = (p_exec - p_plan) . n     [m]   positive: the car is left of the plan
//   longitudinal = (p_plan - p_exec) . h     [m]   positive: the car is behind the plan
//   heading      = wrap(yaw_exec - yaw_plan) [rad] positive: the car points left of the plan
//   speed        = v_plan - v_exec           [m/s] positive: the car is slower than the plan
// Statistics per error: RMS, max = largest |e|, mean = signed bias.
//
// Phases of the turn, from the executed ego and the square intersection box |x|, |y| <= box_half:
//   approach  until the centre of the front bumper first enters the box;
//   box       from then until the centre of the rear bumper, having entered it, has left it;
//   exit      afterwards.
// Phases follow each other in this order and never go back.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/trajectory.h"
#include "common/vehicle_state.h"
#include "planner/drivability.h"
#include "sim/run_log.h"
#include "vehicles/vehicle_params.h"

namespace turnlab::eval {

enum class TurnPhase { kApproach, kBox, kExit };
/// "approach", "box" or "exit".
std::string_view ToString(TurnPhase p);

/// Signed errors of an executed state against a planned state at the same time (convention in
/// the header comment).
struct StateError {
  double lateral = 0.0;       // [m] car left of the plan
  double longitudinal = 0.0;  // [m] car behind the plan
  double heading = 0.0;       // [rad] car yawed left of the plan
  double speed = 0.0;         // [m/s] car slower than the plan
};

/// The errors of `executed` (rear axle) against `planned` (rear axle, the plan's state at
/// executed.t); the frame is the planned state's. No preconditions beyond finite inputs.
StateError ErrorAgainstPlan(const VehicleState& executed, const TrajectoryPoint& planned);

/// The phases of a sequence of executed rear-axle states in time order (header comment), for
/// the intersection box |x|, |y| <= box_half [m] and the car's geometry (length, rear overhang).
std::vector<TurnPhase> TurnPhases(const std::vector<VehicleState>& states, double box_half,
                                  const vehicles::VehicleParams& vehicle);

/// One comparison of executed against planned.
struct TrackingSample {
  double t = 0.0;       // [s] time of the comparison
  double plan_t = 0.0;  // [s] planning instant of the plan compared against
  TurnPhase phase = TurnPhase::kApproach;
  StateError error;
};

/// RMS, largest magnitude and mean of one signed error; NaN when there are no samples.
struct ErrorStats {
  double rms = 0.0;
  double max = 0.0;   // largest |e|
  double mean = 0.0;  // signed bias
};

/// The four errors over a set of samples.
struct PhaseErrors {
  int samples = 0;
  ErrorStats lateral;       // [m]
  ErrorStats longitudinal;  // [m]
  ErrorStats heading;       // [rad]
  ErrorStats speed;         // [m/s]
};

/// How the two drivability models judged the checked plans of a run; the four cells add up to
/// `checked`.
struct AgreementMatrix {
  int checked = 0;
  int both_pass = 0;
  int kinematic_only = 0;  // the kinematic bicycle passes, the Bullet rollout fails
  int bullet_only = 0;     // the Bullet rollout passes, the kinematic bicycle fails
  int both_fail = 0;
};

/// Both verdicts on one checked plan, with the worst errors each model saw.
struct PlanVerdicts {
  double t = 0.0;  // [s] planning instant
  bool kinematic_passed = false;
  bool bullet_passed = false;
  double kinematic_position_m = 0.0;  // [m] worst pair position error (eq. 17)
  double kinematic_heading_rad = 0.0;
  double bullet_position_m = 0.0;  // [m] worst position error of the Bullet rollout
  double bullet_heading_rad = 0.0;
};

struct TrackingReport {
  PhaseErrors overall;
  PhaseErrors approach;
  PhaseErrors box;
  PhaseErrors exit;
  AgreementMatrix drivability;
  std::vector<TrackingSample> samples;  // every comparison, in time order
  std::vector<PlanVerdicts> plans;      // every checked plan, in time order

  /// Flat, CSV-ready columns in a fixed order: samples, lateral_{rms,max,mean}_m,
  /// longitudinal_{rms,max,mean}_m, heading_{rms,max,mean}_rad, speed_{rms,max,mean}_mps, the same
  /// prefixed approach_, box_, exit_ (NaN statistics for a phase without samples), then
  /// drivability_{checked,both_pass,kinematic_only,bullet_only,both_fail}, then the run's largest
  /// threshold inputs (NaN when none; a study can propose thresholds from them, see
  /// RunMaximaSamples): position_max_m (largest |(lateral, longitudinal)|),
  /// bullet_position_max_m and bullet_heading_max_rad (largest Bullet rollout errors of the
  /// kinematic-passed plans).
  std::vector<std::pair<std::string, double>> Columns() const;
};

/// The statistics of `samples` overall and per phase, with no plan verdicts.
TrackingReport SummarizeTracking(std::vector<TrackingSample> samples);

/// The agreement matrix of plans whose sim::PlanRecord::drivability.checked is set.
AgreementMatrix CountAgreement(const std::vector<sim::PlanRecord>& plans);

/// The tracking report of a run: the samples of the header comment from log.ego (every physics
/// step; the sample at t_k is the first with state.t >= t_k) and log.plans, the phases from
/// the intersection of log.scenario, and the agreement of the recorded drivability verdicts.
/// A log without plans or ego samples gives an empty report (0 samples).
TrackingReport ComputeTracking(const sim::RunLog& log);

/// Compares states `executed` (e.g. a rollout of `plan`) with `plan` at their own times, phases
/// from `box_half` [m] and `vehicle`; the plan instant of every sample is plan.start_time().
TrackingReport CompareWithPlan(const std::vector<VehicleState>& executed, const Trajectory& plan,
                               double box_half, const vehicles::VehicleParams& vehicle);

/// The report as a JSON object (text): convention, samples, overall and per-phase statistics,
/// and the agreement matrix; NaN as null. What summary.json holds under "tracking".
std::string TrackingJson(const TrackingReport& report);

// ---------------------------------------------------------------------------------------------
// Thresholds proposed from measured errors (docs/tracking.md "Thresholds").

struct ThresholdOptions {
  double quantile = 0.99;  // [-] of the pooled measured errors
  double margin = 0.25;    // [-] relative margin added on top of the quantile
};

/// One proposed drivability threshold next to the current one.
struct ThresholdProposal {
  std::string field;      // planner::DrivabilityOptions field it replaces
  std::string basis;      // what was measured
  int samples = 0;        // measured values it is taken from
  double measured = 0.0;  // the quantile of the measured values
  double proposed = 0.0;  // measured * (1 + margin)
  double current = 0.0;   // the value in `current`
  double ratio = 0.0;     // proposed / current (> 1: the measurements call for a looser value)
};

/// The measured values thresholds are proposed from, poolable across runs (a study runner can
/// keep them per run and join them at the end).
struct ThresholdSamples {
  std::vector<double> position_m;         // |(lateral, longitudinal)| of every tracking sample
  std::vector<double> heading_rad;        // |heading| of every tracking sample
  std::vector<double> speed_mps;          // |speed| of every tracking sample
  std::vector<double> bullet_position_m;  // worst Bullet rollout error, kinematic-passed plans
  std::vector<double> bullet_heading_rad;

  /// Appends `other`'s values.
  void Append(const ThresholdSamples& other);
};

/// The values of one run's report (see ProposeThresholds).
ThresholdSamples CollectThresholdSamples(const TrackingReport& report);

/// Threshold inputs from per-run maxima, e.g. read back from a study's results.csv: one value
/// per run in each field (position_max_m, heading_max_rad, speed_max_mps, bullet_position_max_m,
/// bullet_heading_max_rad of Columns()), NaNs left out. Proposing from these gives the quantile
/// of the runs' worst errors: more conservative than pooling every sample.
ThresholdSamples RunMaximaSamples(
    const std::vector<std::vector<std::pair<std::string, double>>>& runs);

/// Proposes the thresholds of planner::DrivabilityOptions from pooled measured values (the
/// fields of ThresholdSamples, in the order position_tol_m, heading_tol_rad, speed_tol_mps,
/// bullet_position_tol_m, bullet_heading_tol_rad); see the overload below.
std::vector<ThresholdProposal> ProposeThresholds(const ThresholdSamples& pooled,
                                                 const planner::DrivabilityOptions& current,
                                                 const ThresholdOptions& options = {});

/// Proposes the thresholds of planner::DrivabilityOptions from the runs' errors:
///   position_tol_m, heading_tol_rad, speed_tol_mps (kinematic, per pair) from the pooled samples
///     of every run: |(lateral, longitudinal)|, |heading|, |speed| over one planning period;
///   bullet_position_tol_m, bullet_heading_tol_rad from the worst errors of the Bullet rollout of
///     the plans the kinematic model passed (so the Bullet check flags only the outliers among
///     plans eq. 17 deems drivable).
/// A proposal without measured values has samples 0 and proposed = current.
std::vector<ThresholdProposal> ProposeThresholds(const std::vector<TrackingReport>& runs,
                                                 const planner::DrivabilityOptions& current,
                                                 const ThresholdOptions& options = {});

/// The proposals as a Markdown table: field, basis, samples, measured quantile, proposed, current,
/// proposed / current.
std::string ThresholdsMarkdown(const std::vector<ThresholdProposal>& proposals);

}  // namespace turnlab::eval
