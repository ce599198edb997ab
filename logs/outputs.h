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

/// Writes every output of `log` into `dir` (created if missing). Returns the written paths.
std::vector<std::filesystem::path> WriteRunOutputs(const sim::RunLog& log,
                                                   const std::filesystem::path& dir);

}  // namespace turnlab::logs
