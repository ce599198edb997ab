// The outputs of a tracking study (`turnlab track`, docs/tracking.md): how far the executed
// (Bullet) motion strays from the planned one as the swept parameters change, how often the
// kinematic and the Bullet drivability checks agree, and the thresholds the errors call for.
#pragma once

#include <string>
#include <vector>

#include "study/study.h"

namespace turnlab::study {

/// track.csv: one row per run: run_id, cell, seed, flow_rate_vph, planner, the swept values,
/// status, then every tracking column of eval::TrackingReport::Columns() (docs/tracking.md).
std::string TrackCsv(const StudySpec& spec, std::vector<RunRecord> records);

/// track.md: per swept parameter (per planner without a sweep) the mean tracking errors and the
/// drivability verdicts for each value, the agreement matrix of the two checkers over all
/// checked plans, and thresholds proposed from the runs' largest errors beside the base
/// scenario's planner.icmp.drivability thresholds.
std::string TrackTables(const StudySpec& spec, const std::vector<RunRecord>& records);

}  // namespace turnlab::study
