#include "study/track_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "common/format.h"
#include "eval/statistics.h"
#include "eval/tracking.h"

namespace turnlab::study {
using eval::ProposeThresholds;
using eval::RunMaximaSamples;
using eval::Summarize;
using eval::ThresholdsMarkdown;
using eval::TrackingReport;
namespace {

std::string Get(const RunRecord& r, const std::string& column) {
  for (const auto& [k, v] : r.row) {
    if (k == column) return v;
  }
  return {};
}

double Number(const RunRecord& r, const std::string& column) {
  const std::string v = Get(r, column);
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  return end != nullptr && *end == '\0' ? x : std::numeric_limits<double>::quiet_NaN();
}

// The tracking columns, as MakeRunRecord names them.
std::vector<std::string> TrackingColumns() {
  std::vector<std::string> names;
  for (const auto& [name, value] : TrackingReport{}.Columns()) {
    names.push_back(name == "samples" ? "tracking_samples" : name);
  }
  return names;
}

double Mean(const std::vector<double>& v) {
  std::vector<double> f;
  for (const double x : v) {
    if (std::isfinite(x)) f.push_back(x);
  }
  return f.empty() ? std::numeric_limits<double>::quiet_NaN() : Summarize(f).mean;
}

double Max(const std::vector<double>& v) {
  double m = std::numeric_limits<double>::quiet_NaN();
  for (const double x : v) {
    if (std::isfinite(x) && !(x <= m)) m = x;
  }
  return m;
}

// Sorts values numerically when they are numbers, else as text.
bool ValueLess(const std::string& a, const std::string& b) {
  char* ea = nullptr;
  char* eb = nullptr;
  const double x = std::strtod(a.c_str(), &ea);
  const double y = std::strtod(b.c_str(), &eb);
  if (*ea == '\0' && *eb == '\0' && x != y) return x < y;
  return a < b;
}

struct Group {
  std::vector<const RunRecord*> runs;
};

std::string GroupTable(const std::string& label, const std::map<std::string, Group>& groups,
                       std::vector<std::string> order) {
  std::string out = "| " + label +
                    " | runs | lateral RMS [m] | lateral max [m] | station RMS [m] | heading RMS "
                    "[rad] | speed RMS [m/s] | box lateral RMS [m] | plans checked | both pass | "
                    "kinematic only | Bullet only | both fail | disagree % |\n|---|";
  for (int i = 0; i < 13; ++i) out += "---:|";
  out += "\n";
  std::sort(order.begin(), order.end(), ValueLess);
  for (const auto& key : order) {
    const Group& g = groups.at(key);
    const auto col = [&](const char* name) {
      std::vector<double> v;
      for (const RunRecord* r : g.runs) v.push_back(Number(*r, name));
      return v;
    };
    const auto sum = [&](const char* name) {
      double s = 0.0;
      for (const double x : col(name)) s += std::isfinite(x) ? x : 0.0;
      return s;
    };
    const double checked = sum("drivability_checked");
    const double disagree = sum("drivability_kinematic_only") + sum("drivability_bullet_only");
    out += "| " + key + " | " + std::to_string(g.runs.size()) + " | " +
           FormatCell(Mean(col("lateral_rms_m")), 3) + " | " +
           FormatCell(Max(col("lateral_max_m")), 3) + " | " +
           FormatCell(Mean(col("longitudinal_rms_m")), 3) + " | " +
           FormatCell(Mean(col("heading_rms_rad")), 4) + " | " +
           FormatCell(Mean(col("speed_rms_mps")), 3) + " | " +
           FormatCell(Mean(col("box_lateral_rms_m")), 3) + " | " + FormatCell(checked, 0) + " | " +
           FormatCell(sum("drivability_both_pass"), 0) + " | " +
           FormatCell(sum("drivability_kinematic_only"), 0) + " | " +
           FormatCell(sum("drivability_bullet_only"), 0) + " | " +
           FormatCell(sum("drivability_both_fail"), 0) + " | " +
           (checked > 0 ? FormatCell(100.0 * disagree / checked, 1) : "–") + " |\n";
  }
  return out;
}

}  // namespace

std::string TrackCsv(const StudySpec& spec, std::vector<RunRecord> records) {
  std::sort(records.begin(), records.end(),
            [](const RunRecord& a, const RunRecord& b) { return a.id < b.id; });
  std::vector<std::string> columns = {"run_id", "cell", "seed", "flow_rate_vph", "planner"};
  for (const auto& a : spec.sweep) columns.push_back(a.column);
  columns.push_back("status");
  for (const auto& c : TrackingColumns()) columns.push_back(c);
  std::string out;
  for (std::size_t i = 0; i < columns.size(); ++i) out += (i ? "," : "") + columns[i];
  out += "\n";
  for (const auto& r : records) {
    for (std::size_t i = 0; i < columns.size(); ++i) out += (i ? "," : "") + Get(r, columns[i]);
    out += "\n";
  }
  return out;
}

std::string TrackTables(const StudySpec& spec, const std::vector<RunRecord>& records) {
  std::string out = "# Tracking study " + spec.name + "\n\n" + std::to_string(records.size()) +
                    " runs of base scenario `" + spec.scenario +
                    "`. Errors of the executed (Bullet) against the planned motion at the "
                    "planning instants (docs/tracking.md): means over runs of the per-run RMS, "
                    "the largest per-run max.\n\n";
  std::vector<const RunRecord*> ok;
  for (const auto& r : records) {
    if (Get(r, "status") != "error") ok.push_back(&r);
  }
  // one table per swept parameter, or per planner without a sweep
  std::vector<std::pair<std::string, std::string>> axes;  // (title, column)
  for (const auto& a : spec.sweep) axes.emplace_back(a.path, a.column);
  if (axes.empty() || spec.planners.size() > 1) axes.emplace_back("planner", "planner");
  for (const auto& [title, column] : axes) {
    std::map<std::string, Group> groups;
    std::vector<std::string> order;
    for (const RunRecord* r : ok) {
      const std::string key = Get(*r, column);
      if (!groups.count(key)) order.push_back(key);
      groups[key].runs.push_back(r);
    }
    out += "## By " + title + "\n\n" + GroupTable(column, groups, order) + "\n";
  }

  // agreement matrix over every checked plan
  double both = 0, kin = 0, bul = 0, fail = 0, checked = 0;
  for (const RunRecord* r : ok) {
    const auto add = [&](double& into, const char* name) {
      const double x = Number(*r, name);
      if (std::isfinite(x)) into += x;
    };
    add(both, "drivability_both_pass");
    add(kin, "drivability_kinematic_only");
    add(bul, "drivability_bullet_only");
    add(fail, "drivability_both_fail");
    add(checked, "drivability_checked");
  }
  out += "## Agreement of the drivability checkers\n\n" + FormatCell(checked, 0) +
         " plans checked by both models (simulation.check_drivability).\n\n"
         "| kinematic (eq. 17) \\ Bullet rollout | passes | fails |\n| --- | ---: | ---: |\n"
         "| passes | " +
         FormatCell(both, 0) + " | " + FormatCell(kin, 0) + " |\n| fails | " + FormatCell(bul, 0) +
         " | " + FormatCell(fail, 0) + " |\n\n";

  // thresholds from the runs' largest errors
  std::vector<std::vector<std::pair<std::string, double>>> rows;
  for (const RunRecord* r : ok) {
    std::vector<std::pair<std::string, double>> row;
    for (const auto& c : TrackingColumns()) row.emplace_back(c, Number(*r, c));
    rows.push_back(std::move(row));
  }
  const auto proposals =
      ProposeThresholds(RunMaximaSamples(rows), spec.base.planner.icmp.drivability);
  out +=
      "## Proposed drivability thresholds\n\nThe 99th percentile of the runs' largest errors "
      "plus 25 %, beside the thresholds of the base scenario (`planner.icmp.drivability`); "
      "ratio > 1: the measured errors call for a looser threshold. Over every run:\n\n" +
      ThresholdsMarkdown(proposals) + "\n";
  // the same per value of the first swept parameter: a threshold is proposed for the
  // conditions the planner must handle, not pooled over a sliding car and a gripping one
  if (!spec.sweep.empty()) {
    const SweepAxis& axis = spec.sweep.front();
    std::map<std::string, std::vector<std::vector<std::pair<std::string, double>>>> by_value;
    std::vector<std::string> order;
    for (std::size_t i = 0; i < ok.size(); ++i) {
      const std::string v = Get(*ok[i], axis.column);
      if (!by_value.count(v)) order.push_back(v);
      by_value[v].push_back(rows[i]);
    }
    std::sort(order.begin(), order.end(), ValueLess);
    out += "Per value of " + axis.path + " (proposed, with proposed / current):\n\n| " +
           axis.column + " |";
    for (const auto& p : proposals) out += " `" + p.field + "` |";
    out += "\n|---|";
    for (std::size_t i = 0; i < proposals.size(); ++i) out += "---:|";
    out += "\n";
    for (const auto& v : order) {
      const auto per =
          ProposeThresholds(RunMaximaSamples(by_value[v]), spec.base.planner.icmp.drivability);
      out += "| " + v + " |";
      for (const auto& p : per) {
        out += " " +
               (p.samples > 0 ? (std::isfinite(p.proposed) ? FormatG(p.proposed, 3) : "–") + " (" +
                                    FormatCell(p.ratio, 2) + ")"
                              : std::string("–")) +
               " |";
      }
      out += "\n";
    }
    out += "\n";
  }
  return out;
}

}  // namespace turnlab::study
