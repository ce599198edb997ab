// Writing a run's outputs (docs/outputs.md): summary.json, tracks.csv (INTERACTION format),
// ego.csv, drivers.csv, plans.jsonl. Every file is written atomically; a run that failed midway
// still writes everything it recorded, with status "error" in the summary.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "sim/run_log.h"

namespace turnlab::sim {

/// Summary statistics of per-cycle planner times [ms].
struct TimingStats {
  int cycles = 0;
  double median_ms = 0.0;
  double p99_ms = 0.0;
  double max_ms = 0.0;
};
TimingStats PlannerTiming(const RunLog& log);

/// tracks.csv: track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width at the
/// recording instants; the ego is track 0, positions are footprint centres.
std::string TracksCsv(const RunLog& log);
std::string EgoCsv(const RunLog& log);
std::string DriversCsv(const RunLog& log);
std::string PlansJsonl(const RunLog& log);
std::string SummaryJson(const RunLog& log);

/// Writes every output of `log` into `dir` (created if missing). Returns the written paths.
std::vector<std::filesystem::path> WriteRunOutputs(const RunLog& log,
                                                   const std::filesystem::path& dir);

}  // namespace turnlab::sim
