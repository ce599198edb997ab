// Synthetic naturalistic data for the conflict-point GMMs (paper §3.4; docs/design.md,
// "ICMP planner" step 3): many short runs of the human left-turn driver (datasets/human_driver.h)
// through seeded oncoming flows, and for every interaction the GMM input vector at the moment the
// human committed to its crossing together with where its executed path actually crossed the
// vehicle's lane centreline.
//
// Inputs are in the ego's approach frame (x along the approach heading, y to its left):
//   dx, dy = oncoming front bumper - ego reference point (rear axle) [m],
//   b_l = ego heading - approach heading in (-pi, pi] [rad], v_l ego speed, v_s oncoming speed
//   [m/s]; following rows add d_f (bumper-to-bumper gap to the preceding vehicle in the lane that
//   has not cleared the ego's path, when within following_range_m) and v_f (its speed).
// Output d [m]: distance along the lane from the vehicle's front bumper at the commit instant to
// the point where the ego's executed reference-point path crossed the lane centreline (negative
// when the vehicle's front was already past it).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/error.h"
#include "datasets/human_driver.h"
#include "sim/run_log.h"
#include "sim/scenario.h"
#include "world/intersection.h"

namespace turnlab::datasets {

/// Which oncoming vehicles of a run count as interactions.
struct InteractionOptions {
  double following_range_m = 60.0;  // [m] a preceding vehicle this close makes a following row
  double max_distance_m = 100.0;    // [m] vehicles after a lane's first need d at most this
  int max_per_lane = 3;             // rows per lane at most (front to back)
};

/// One interaction: a row of the data set.
struct InteractionRow {
  int run = 0;
  int seed = 0;
  double flow_rate_vph = 0.0;  // [veh/h] total oncoming flow of the run
  int lane = 0;
  int vehicle = 0;         // track id
  bool following = false;  // model "following" (else "leading")
  double v_l = 0.0;        // [m/s]
  double b_l = 0.0;        // [rad]
  double dx = 0.0;         // [m]
  double dy = 0.0;         // [m]
  double v_s = 0.0;        // [m/s]
  double d_f = 0.0;        // [m] following rows only
  double v_f = 0.0;        // [m/s] following rows only
  double d = 0.0;          // [m]
};

/// The interactions of one run of the human driver: none when it never committed ("commit" in
/// the plan log) or never crossed a lane. The commit instant must be a recording instant
/// (record_dt_s = planning_dt_s). Vehicles that have not cleared the ego's path are those whose
/// rear bumper is not past the lane's conflict zone (world::OncomingLane::zone_out_s); per lane,
/// front to back, the first one is always recorded, later ones while d <= max_distance_m, at
/// most max_per_lane. `run` is copied into the rows.
std::vector<InteractionRow> ExtractInteractions(const sim::RunLog& log,
                                                const world::Intersection& intersection,
                                                const InteractionOptions& options, int run);

/// Options of Synthesize. Run i draws its flow uniformly in flow group i mod 3 (low
/// [low_min_vph, low_max_vph], medium (low_max_vph, medium_max_vph], high (medium_max_vph,
/// high_max_vph]), its scenario seed, the ego's start and the human's traits from streams forked
/// off `seed`.
struct SynthOptions {
  int count = 3000;  // interactions to collect, at least
  std::uint64_t seed = 1;
  int max_runs = 100000;               // give up after this many runs
  double duration_s = 45.0;            // [s] per run (a run stops when the human has crossed)
  double low_min_vph = 200.0;          // [veh/h]
  double low_max_vph = 800.0;          // [veh/h] the paper's flow groups (§5.3)
  double medium_max_vph = 1200.0;      // [veh/h]
  double high_max_vph = 1800.0;        // [veh/h]
  double start_distance_min_m = 15.0;  // [m] ego front bumper before the stop line at t = 0
  double start_distance_max_m = 40.0;  // [m]
  double start_speed_min_mps = 4.0;    // [m/s]
  double start_speed_max_mps = 10.0;   // [m/s]
  InteractionOptions interactions;
  HumanDriverParams human;
};

/// The scenario of run `run` (driven by the human through a sim::PlannerFactory), and the human's
/// traits for it.
sim::Scenario SynthScenario(const SynthOptions& options, int run);
HumanTraits SynthHumanTraits(const SynthOptions& options, const sim::Scenario& scenario);

/// Counts of a synthesis.
struct SynthStats {
  int runs = 0;
  int completed = 0;
  int collisions = 0;
  int timeouts = 0;  // the human never crossed within duration_s
  int errors = 0;
  int rows = 0;
  int following_rows = 0;
};

/// Progress callback: after every run, with the counts so far.
using SynthProgress = std::function<void(const SynthStats&)>;

/// Runs the human driver until `count` interactions are collected (or max_runs runs), in run
/// order, so the same options give the same rows. Runs ending in a collision contribute no rows
/// (they are counted). Throws std::invalid_argument on invalid options.
std::vector<InteractionRow> Synthesize(const SynthOptions& options, SynthStats* stats = nullptr,
                                       const SynthProgress& progress = nullptr);

/// The rows as CSV with the header
/// run,seed,flow_rate_vph,lane,vehicle,model,v_l,b_l,dx,dy,v_s,d_f,v_f,d
/// (model = leading|following; d_f and v_f empty on leading rows; 6 decimals).
std::string InteractionsCsv(const std::vector<InteractionRow>& rows);

/// Bad CSV input: the message names the file, the line (1-based, the header is line 1) and the
/// column.
class CsvError : public InputError {
 public:
  using InputError::InputError;
};

/// Numeric columns read from a CSV file.
struct CsvColumns {
  std::vector<std::string> names;  // as requested
  Eigen::MatrixXd data;            // one row per kept data line, one column per name
  int lines_read = 0;              // data lines in the file (before filtering)
};

/// Reads the columns `columns` (at least one) of the CSV file `path` (header line of column
/// names, comma-separated fields, no quoting), keeping the lines whose column `first` equals
/// `second` for every filter. Throws CsvError ("data.csv:12: column \"dx\": \"abc\" is not a
/// number") for a missing or unreadable file, an empty file, a missing column (listing the
/// columns there are), a line with the wrong number of fields, an empty or non-numeric field or a
/// non-finite number in a requested column of a kept line, and when no line is kept.
CsvColumns LoadCsvColumns(const std::filesystem::path& path,
                          const std::vector<std::string>& columns,
                          const std::vector<std::pair<std::string, std::string>>& filters = {});

}  // namespace turnlab::datasets
