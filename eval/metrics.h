// Metrics of one run (docs/design.md, "Metrics", docs/metrics.md), computed from its log alone, so
// a run folder read back (logs/run_folder.h) can be re-scored without simulating again.
//
// Conventions: SI units (s, m, m/s, m/s^2, m/s^3, ms for planner times); times count from t = 0 of
// the run. Values that do not exist for a run (no conflict, no jerk sample, no TTC) are NaN in
// RunMetrics and in Columns(), null in MetricsJson(); an infinite TTC (never on a collision
// course) is +infinity in RunMetrics, NaN in Columns() with ttc_finite = 0.
//
// - PET (post-encroachment time) per oncoming vehicle i: the conflict area C_i is the
//   intersection of the ego's and the vehicle's executed swept footprints; the first road user
//   is the one that enters C_i first; PET_i = t_enter(second) - t_exit(first) [s]. Swept
//   footprints are rasterised on a square grid (MetricsOptions::pet_cell_m): a cell belongs to a
//   footprint's sweep when its centre lies inside the footprint at some recorded instant; the
//   entry and exit times of each cell are interpolated between the recorded instants on the
//   signed distance of the cell centre to the footprint. Vehicle poses are interpolated
//   linearly between their 10 Hz records (sub-steps of at most a quarter of the vehicle's
//   length). PET_i < 0 means the second user entered C_i before the first had left it.
// - Jerk: a Savitzky-Golay filter (cubic, 0.5 s window, fitted on the ego's forward speed at the
//   physics step, window shifted inside the data at the ends) gives speed, acceleration and
//   jerk (its second derivative); jerk is resampled at 10 Hz from t = 0 to the exit.
#pragma once

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "sim/run_log.h"
#include "world/signal.h"

namespace turnlab::eval {

/// Parameters of the metrics; the defaults are those of docs/design.md.
struct MetricsOptions {
  double pet_cell_m = 0.05;          // [m] grid cell of the swept-footprint rasterisation
  double pet_conflict_max_s = 8.0;   // [s] PET <= this counts as a conflict (paper 5.3.1)
  double pet_severe_s = 1.0;         // [s] PET < this is a severe conflict
  double sg_window_s = 0.5;          // [s] Savitzky-Golay window (odd number of samples)
  int sg_order = 3;                  // polynomial order of the filter
  double jerk_rate_hz = 10.0;        // [Hz] resampling of the jerk signal
  double jerk_threshold_mps3 = 1.0;  // [m/s^3] |jerk| above this counts in jerk_share_over_1
  double ttc_horizon_s = 5.0;        // [s] eq. 18 look-ahead
  double ttc_inflate_m = 0.2;        // [m] eq. 18 box inflation
  double far_line_m = 50.0;          // [m] past the exit line D: the end of travel_time_far_s
};

/// PET of one oncoming vehicle whose swept footprint meets the ego's.
struct VehiclePet {
  int vehicle_id = 0;
  double pet = 0.0;            // [s] t_enter(second) - t_exit(first)
  bool ego_first = false;      // the ego entered the conflict area first
  double ego_enter = 0.0;      // [s] the ego's first and last occupancy of the conflict area
  double ego_exit = 0.0;       // [s]
  double vehicle_enter = 0.0;  // [s]
  double vehicle_exit = 0.0;   // [s]
  double area_m2 = 0.0;        // [m^2] area of the conflict area (cells times cell area)
};

/// Intention prediction of one (run, vehicle) pair (docs/design.md, "Metrics").
struct PredictionRecord {
  int vehicle_id = 0;
  double cycle_t = 0.0;        // [s] time of the planning cycle the prediction is taken from
  bool at_commitment = false;  // the ego never entered a conflict zone: the last cycle up to
                               // the driver's commitment that tried the vehicle
  std::string predicted;       // "yield" (the cooperating vehicle), "preempt", or "none"
  std::string actual;          // the driver's frozen decision: "yield", "preempt" or "none"
  std::string order_actual;    // who entered the conflict area first: "preempt" (the vehicle),
                               // "yield" (the ego), "none" (neither reached it)
};

/// Confusion counts with positive class = preempt; records with "none" on either side are not
/// counted.
struct ConfusionCounts {
  int tp = 0;  // predicted preempt, was preempt
  int fp = 0;  // predicted preempt, was yield
  int tn = 0;  // predicted yield, was yield
  int fn = 0;  // predicted yield, was preempt
};

/// One scalar metric: its column name, its value, and whether it is a count or a 0/1 flag
/// (written as an integer in JSON).
struct MetricColumn {
  std::string name;
  double value = 0.0;
  bool count = false;
};

struct RunMetrics {
  // PET
  double pet_s = std::numeric_limits<double>::quiet_NaN();  // [s] min over conflict vehicles
  int pet_vehicle = 0;                                      // id of the vehicle of pet_s (0: none)
  int pet_vehicles = 0;          // vehicles with PET <= pet_conflict_max_s
  int severe_conflicts = 0;      // vehicles with PET < pet_severe_s
  bool no_conflict = true;       // pet_vehicles == 0
  std::vector<VehiclePet> pets;  // every vehicle whose sweep meets the ego's, by id
  // travel time
  double travel_time_s = 0.0;  // [s] exit-line crossing, or the run duration when it did not
  bool crossed = false;        // the ego crossed the exit line
  bool timed_out = false;      // the run ended by timeout
  // travel time to the far line, far_line_m past D along the nominal path (docs/metrics.md):
  // when the ego's reference point reached it; the run duration when the run ended (timeout,
  // collision, error) before it did; NaN when the run completed but its record stops short of
  // the line (simulation.run_out_m below far_line_m, or an exit leg too short)
  double travel_time_far_s = std::numeric_limits<double>::quiet_NaN();  // [s]
  // the signal when the ego's footprint first entered its first conflict zone (first_zone_t):
  // "green", "yellow", "red" (all-red included) or "none" (no signal, or never entered)
  std::string turn_phase = "none";
  double turn_cycle_s = std::numeric_limits<double>::quiet_NaN();  // [s] cycle time then
  // jerk (10 Hz samples of the filtered signal from t = 0 to the exit)
  double jerk_mean = std::numeric_limits<double>::quiet_NaN();          // [m/s^3]
  double jerk_sd = std::numeric_limits<double>::quiet_NaN();            // [m/s^3] sample SD (n - 1)
  double jerk_rms = std::numeric_limits<double>::quiet_NaN();           // [m/s^3]
  double jerk_share_over_1 = std::numeric_limits<double>::quiet_NaN();  // share |jerk| > 1
  double jerk_min = std::numeric_limits<double>::quiet_NaN();           // [m/s^3]
  double jerk_max = std::numeric_limits<double>::quiet_NaN();           // [m/s^3]
  std::vector<double> jerk_samples;  // [m/s^3] signed, at t = k / jerk_rate_hz
  // TTC (eq. 18 on executed states at the recording instants, every vehicle)
  double ttc_min_s = std::numeric_limits<double>::infinity();   // [s]
  double ttc_min_t = std::numeric_limits<double>::quiet_NaN();  // [s] when
  int ttc_min_vehicle = 0;                                      // against which vehicle
  // collisions
  int collisions = 0;      // recorded contacts
  bool collision = false;  // any contact, or status collision
  // dynamics (filtered, from t = 0 to the exit)
  double max_decel_mps2 = 0.0;      // [m/s^2] largest -dv/dt (0 when it never slowed)
  double max_lat_accel_mps2 = 0.0;  // [m/s^2] largest |v * yaw_rate|
  // planner time per cycle
  int planner_cycles = 0;
  double planner_median_ms = 0.0;
  double planner_p99_ms = 0.0;
  double planner_max_ms = 0.0;
  // intention prediction
  double first_zone_t = -1.0;  // [s] the ego's footprint first entered a crossed lane (-1 never)
  std::vector<PredictionRecord> predictions;
  ConfusionCounts pred;        // against the drivers' decisions
  ConfusionCounts pred_order;  // against the order-based outcome

  /// The scalar metrics as CSV-ready columns, in a fixed order (docs/metrics.md): booleans 0/1,
  /// missing values NaN.
  std::vector<MetricColumn> Columns() const;
  /// The signal metrics (travel_time_far_s, turn_cycle_s), apart from Columns() so that the
  /// columns of studies without a signal keep their order; turn_phase is a string beside them.
  std::vector<MetricColumn> SignalColumns() const;
};

/// The phase of `plan` at the ego's first entry into a conflict zone at `first_zone_t` [s]:
/// "none" when the plan is off or first_zone_t < 0 (never entered).
std::string PhaseAtFirstZone(const world::SignalPlan& plan, double first_zone_t);

/// First time [s] at which the recorded station path_s reaches `station` [m] (linear between
/// samples), or NaN when it never does.
double TimeAtStation(const std::vector<sim::EgoSample>& ego, double station);

/// Summary statistics of per-cycle planner times [ms].
struct TimingStats {
  int cycles = 0;
  double median_ms = 0.0;
  double p99_ms = 0.0;
  double max_ms = 0.0;
};
TimingStats PlannerTiming(const sim::RunLog& log);

/// Every metric of `log` (see the header comment and docs/metrics.md). Builds the intersection
/// from log.scenario (sim::MakeIntersection). Works on partial logs (errors, collisions, timeouts):
/// what cannot be computed is NaN. Throws std::invalid_argument when `options` are invalid.
RunMetrics ComputeMetrics(const sim::RunLog& log, const MetricsOptions& options = {});

/// The metrics as a JSON object text (the "metrics" object of summary.json): the columns, plus
/// the per-vehicle PETs, the prediction records and the jerk samples. Non-finite values: null.
std::string MetricsJson(const RunMetrics& m);

/// MetricsJson(ComputeMetrics(log)) with default options, or {"error": "..."} when the log
/// cannot be scored; never throws for a bad log. The "metrics" object of summary.json.
std::string MetricsJson(const sim::RunLog& log);

/// Confusion counts of `records` against `actual` (member pointer to actual or order_actual).
ConfusionCounts CountPredictions(const std::vector<PredictionRecord>& records,
                                 std::string PredictionRecord::*actual);

/// Savitzky-Golay smoothing or differentiation of samples `y` taken every `dt` [s]: for every
/// sample, the `derivative`-th derivative at that sample of the least-squares polynomial of
/// degree `order` fitted on `window` samples (odd) centred on it, the window shifted to stay
/// inside the data at the ends. Needs y.size() >= window > order >= derivative; otherwise
/// throws std::invalid_argument.
std::vector<double> SavitzkyGolay(const std::vector<double>& y, double dt, int window, int order,
                                  int derivative);

}  // namespace turnlab::eval
