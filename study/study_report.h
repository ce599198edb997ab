// The tables and the HTML report of a study (docs/studies.md), from its run records: Table 1
// of the paper (intention prediction, predicted vs actual reaction) and Table 2 (PET, travel
// time and jerk per flow group, with Wilcoxon rank-sum and signed-rank p-values of the reference
// planner against every other).
#pragma once

#include <string>
#include <vector>

#include "study/study.h"

namespace turnlab::study {

/// table.md: the run counts, Table 1 (per planner that predicts, and per sweep point when the
/// study sweeps), Table 2 (per flow group), collisions and severe conflicts. The reference
/// planner is "icmp" when the study runs it, else its first planner. Records may be any subset
/// of the study's runs (a shard): the tables then say how many runs they cover.
std::string StudyTables(const StudySpec& spec, const std::vector<RunRecord>& records);

/// report.html: the tables of `table_md` and the figures (file names in figures/), one page.
std::string StudyReportHtml(const StudySpec& spec, const std::vector<RunRecord>& records,
                            const std::string& table_md, const std::vector<std::string>& figures);

}  // namespace turnlab::study
