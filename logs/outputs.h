// Writing a run's outputs (docs/outputs.md): summary.json, tracks.csv (INTERACTION format),
// ego.csv, drivers.csv, plans.jsonl. Every file is written atomically; a run that failed midway
// still writes everything it recorded, with status "error" in the summary.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "sim/run_log.h"

namespace turnlab::logs {

/// tracks.csv: track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width at the
/// recording instants; the ego is track 0, positions are footprint centres.
std::string TracksCsv(const sim::RunLog& log);
std::string EgoCsv(const sim::RunLog& log);
std::string DriversCsv(const sim::RunLog& log);
std::string PlansJsonl(const sim::RunLog& log);
std::string SummaryJson(const sim::RunLog& log);

/// scene.json (docs/outputs.md): the scenario and planner names, the intersection parameters, the
/// ego's box and wheel radius and the planner's threshold H, for scripts (scripts/study_figures.py
/// reads H from it). Not written by WriteRunOutputs; nothing in turnlab reads it back (the
/// renderer takes the same values from scenario.yaml).
std::string SceneJson(const sim::Scenario& scenario);

/// Writes every output of `log` into `dir` (created if missing). Returns the written paths.
std::vector<std::filesystem::path> WriteRunOutputs(const sim::RunLog& log,
                                                   const std::filesystem::path& dir);

}  // namespace turnlab::logs
