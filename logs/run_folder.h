// Reading a run folder (docs/outputs.md) back into a sim::RunLog, so a run can be re-scored
// (eval/metrics.h, `turnlab score RUN_DIR`) without simulating it again.
//
// What comes back: the scenario from scenario.yaml; planner, status, message, duration, travel
// time, collisions and the drivers' outcomes from summary.json; every ego sample from ego.csv;
// the oncoming vehicles at the recording instants from tracks.csv (pose, box) joined row by row
// with drivers.csv (lane, station, speed, acceleration, driver memory); the planning cycles from
// plans.jsonl (decision, predictions, candidates, timing, the trajectory as written: every 0.2 s,
// position and speed only). Values carry the files' precision (docs/outputs.md). Not written to
// the folder and so left at their defaults: the drivers' spawn times and perception factors,
// the plans' paths and per-plan drivability verdicts, the drivers' internal perception state.
#pragma once

#include <filesystem>
#include <stdexcept>

#include "logs/csv_table.h"  // RunFolderError
#include "sim/run_log.h"

namespace turnlab::logs {

/// Reads the run folder `dir` written by WriteRunOutputs (logs/outputs.h). Throws RunFolderError
/// for a missing or unreadable file, a malformed CSV row or JSON line, a missing column or key,
/// a value of the wrong type, times that go back, or tracks.csv and drivers.csv rows that do not
/// match; sim::ScenarioError (sim/scenario_loader.h) for a bad scenario.yaml.
sim::RunLog ReadRunFolder(const std::filesystem::path& dir);

}  // namespace turnlab::logs
