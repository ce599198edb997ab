// Reading a run folder (docs/outputs.md) back into a sim::RunLog, so a run can be re-scored
// (eval/metrics.h, `turnlab score RUN_DIR`) and rendered (replay/run_scene.h, `turnlab render
// RUN_DIR` and `turnlab run --video`) without simulating it again.
//
// What comes back: the scenario from scenario.yaml; planner, status, message, duration, travel
// time, collisions and the drivers' outcomes from summary.json; every ego sample from ego.csv
// (state, controls, reference, errors and the Bullet chassis and wheel poses the renderer
// draws); the oncoming vehicles at the recording instants from tracks.csv (pose, box) joined row
// by row with drivers.csv (lane, station, speed, acceleration, driver memory: decision, a_c, ...);
// the planning cycles from plans.jsonl (decision, predictions, candidates with their conflict
// points, timing, the trajectory as written: every 0.2 s, position and speed only). Values carry
// the files' precision (docs/outputs.md); tracks.csv's vx, vy must be there but are not kept (a
// vehicle's velocity is its drivers.csv speed along psi_rad). Not written to the folder and so
// left at their defaults: the drivers' spawn times and perception factors, the plans' paths and
// per-plan drivability verdicts, the drivers' internal perception state.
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
