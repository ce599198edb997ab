// Studies (docs/studies.md): many runs of one base scenario, grouped in cells (e.g. the paper's
// flow groups, §5.3), with fields set, drawn per scenario or swept over a grid, each scenario
// run by every planner with the same seed and so the same oncoming population. This file holds
// the pure part: reading a study file, expanding it into runs, and turning one run's log into
// its record. The process pool, progress and files live in app/study_commands.cpp.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sim/run_log.h"
#include "sim/scenario.h"

namespace turnlab::study {

/// One field of the scenario given a value by a study: a dotted scenario path (e.g.
/// "traffic.flow_rate_vph") and a YAML value in flow style (e.g. "900", "[0.5, 0.5]").
struct FieldSetting {
  std::string path;
  std::string value;
  int line = 0;  // line of the setting in the study file
};

/// A field drawn per scenario, uniformly in [lo, hi].
struct FieldDraw {
  std::string path;
  double lo = 0.0;
  double hi = 0.0;
  int line = 0;
};

/// A swept field: every run of a cell is repeated for each value.
struct SweepAxis {
  std::string path;
  std::string column;               // results.csv column: the path's last part, or the path
  std::vector<std::string> values;  // YAML values in flow style
  int line = 0;
};

/// A group of scenarios with their own settings and draws (e.g. one flow group).
struct StudyCell {
  std::string name;
  std::vector<FieldSetting> set;
  std::vector<FieldDraw> draw;
  int line = 0;
};

/// The run kept with its whole log (case/ in the study folder, paper Fig. 12).
struct StudyCase {
  std::string cell;
  int scenario = 0;
  std::string planner;
};

struct StudySpec {
  std::string name;
  std::string source;    // the study file
  std::string scenario;  // as written: an embedded name or a path
  sim::Scenario base;    // the loaded base scenario
  std::vector<std::string> planners;
  int seed = 1;                   // study seed: scenario seeds and draws derive from it
  int scenarios = 1;              // scenarios per cell
  std::vector<FieldSetting> set;  // for every run
  std::vector<FieldDraw> draw;    // for every scenario
  std::vector<StudyCell> cells;   // at least one (a study without cells has one, "all")
  std::vector<SweepAxis> sweep;   // grid over every combination of values
  StudyCase figure_case;          // planner empty: none
  std::string text;               // the study file's text, copied into the study folder
};

/// Reads and checks a study file. Relative scenario paths are resolved against the study
/// file's folder. Throws sim::ScenarioError (sim/scenario_loader.h) naming the study file, line and
/// field for every problem, including a setting that the scenario does not accept.
StudySpec LoadStudyFile(const std::filesystem::path& path);
/// As LoadStudyFile for text; `source_name` stands for the file and `base_dir` for its folder.
StudySpec LoadStudyText(std::string_view yaml, const std::string& source_name,
                        const std::filesystem::path& base_dir);

/// One run of a study.
struct StudyRun {
  int index = 0;   // position in the study's run order
  std::string id;  // unique, file-name safe: CELL[-pPOINT]-KKK-PLANNER
  std::string cell;
  int scenario = 0;  // index within the cell
  int point = 0;     // index of the sweep point (0 without a sweep)
  std::string planner;
  sim::Scenario resolved;                                  // the scenario this run simulates
  std::vector<std::pair<std::string, std::string>> swept;  // column -> value
};

/// Every run, in a fixed order: cell, scenario, sweep point, planner. The scenario seed and the
/// drawn values depend on the study seed, cell and scenario index only, so every planner and
/// every sweep point of a scenario meets the same oncoming population. Throws sim::ScenarioError
/// naming the study file and the setting when a resolved scenario is invalid.
std::vector<StudyRun> ExpandStudy(const StudySpec& spec);

/// Whether `planner` names a peer simulator's left-turner rather than a planner: `sumo`
/// (peer/sumo_peer.h), which a study runs on the same scenarios as its planners.
bool IsPeer(std::string_view planner);

/// The runs of shard `shard` (1-based) of `count`: every count-th run, so shards are balanced
/// and their union is the whole study. Throws std::invalid_argument unless 1 <= shard <= count.
std::vector<StudyRun> ShardOf(std::vector<StudyRun> runs, int shard, int count);

/// Flow group of the paper (§5.3): "low" up to 800 veh/h, "medium" up to 1200, "high" above.
std::string_view FlowGroup(double flow_rate_vph);

/// One planning cycle of a run, for cycles.csv (Fig. 16).
struct CycleRecord {
  int vehicles = 0;    // oncoming vehicles in the cycle's snapshot
  double ms = 0.0;     // the planner's wall time
  int candidates = 0;  // cooperation candidates the cycle tried (the ICMP's; 0 for the others)
  bool operator==(const CycleRecord&) const = default;
};

/// The record of one finished run, as stored in runs/RUN_ID.json: the results.csv row, the
/// wall times, and the samples the figures need.
struct RunRecord {
  std::string id;
  std::vector<std::pair<std::string, std::string>> row;  // results.csv, in column order
  std::vector<std::pair<std::string, double>> timing;    // timing.csv (wall time, ms)
  std::vector<std::pair<double, double>> jerk;           // (t [s], jerk [m/s^3]) at 10 Hz
  std::vector<CycleRecord> cycles;                       // per planning cycle
};

/// The record of `run` from its log: identification, status, every metric of the run.
RunRecord MakeRunRecord(const StudyRun& run, const sim::RunLog& log);
/// The record of a run that failed outside the simulation (e.g. its process crashed).
RunRecord FailedRunRecord(const StudyRun& run, const std::string& message);

std::string RecordJson(const RunRecord& record);
/// Parses RecordJson's text; throws std::runtime_error naming `source` when it is not one.
RunRecord ParseRecordJson(std::string_view text, const std::string& source);

/// The study's tables, from the records of its runs (any order; sorted by id inside).
std::string ResultsCsv(std::vector<RunRecord> records);
std::string TimingCsv(std::vector<RunRecord> records);
std::string SamplesCsv(std::vector<RunRecord> records);
std::string CyclesCsv(std::vector<RunRecord> records);

}  // namespace turnlab::study
