#include "study/study_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <stdexcept>
#include <string_view>

#include "common/format.h"
#include "eval/statistics.h"

namespace turnlab::study {
using eval::Summarize;
using eval::Summary;
using eval::WilcoxonRankSum;
using eval::WilcoxonSignedRank;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Get(const RunRecord& r, std::string_view column) {
  for (const auto& [k, v] : r.row) {
    if (k == column) return v;
  }
  return {};
}

double Number(const RunRecord& r, std::string_view column) {
  const std::string v = Get(r, column);
  if (v.empty()) return kNaN;
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  return end != nullptr && *end == '\0' ? x : kNaN;
}

// The scenario a run belongs to, the same for every planner: its id without the planner.
std::string PairKey(const RunRecord& r) {
  const std::string planner = Get(r, "planner");
  const std::string& id = r.id;
  if (id.size() > planner.size() + 1 &&
      id.compare(id.size() - planner.size(), planner.size(), planner) == 0) {
    return id.substr(0, id.size() - planner.size() - 1);
  }
  return id;
}

std::string FormatP(double p) {
  if (!std::isfinite(p)) return "–";
  if (p < 0.001) return "<0.001";
  return FormatCell(p, 3);
}

std::string MeanSd(const std::vector<double>& v, int decimals = 2) {
  std::vector<double> finite;
  for (const double x : v) {
    if (std::isfinite(x)) finite.push_back(x);
  }
  if (finite.empty()) return "–";
  const Summary s = Summarize(finite);
  return FormatCell(s.mean, decimals) + " (" + (s.n > 1 ? FormatCell(s.sd, decimals) : "–") + ")";
}

bool AnyFinite(const std::vector<double>& v) {
  return std::any_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

std::string RankSumP(const std::vector<double>& x, const std::vector<double>& y) {
  if (!AnyFinite(x) || !AnyFinite(y)) return "–";
  return FormatP(WilcoxonRankSum(x, y).p_value);
}

// Signed-rank p of the values of `a` and `b` paired by scenario.
std::string SignedRankP(const std::map<std::string, double>& a,
                        const std::map<std::string, double>& b) {
  std::vector<double> x, y;
  for (const auto& [key, va] : a) {
    const auto it = b.find(key);
    if (it == b.end() || !std::isfinite(va) || !std::isfinite(it->second)) continue;
    x.push_back(va);
    y.push_back(it->second);
  }
  if (x.empty()) return "–";
  return FormatP(WilcoxonSignedRank(x, y).p_value);
}

std::vector<std::string> PlannersOf(const StudySpec& spec, const std::vector<RunRecord>& records) {
  std::vector<std::string> out;
  for (const auto& p : spec.planners) {
    if (std::any_of(records.begin(), records.end(),
                    [&](const RunRecord& r) { return Get(r, "planner") == p; })) {
      out.push_back(p);
    }
  }
  return out;
}

std::string Reference(const std::vector<std::string>& planners) {
  if (std::find(planners.begin(), planners.end(), "icmp") != planners.end()) return "icmp";
  return planners.empty() ? std::string() : planners.front();
}

struct Confusion {
  double tp = 0, fp = 0, tn = 0, fn = 0;
  double n() const { return tp + fp + tn + fn; }
  void Add(const RunRecord& r, const std::string& prefix) {
    const auto add = [&](double& into, const char* what) {
      const double x = Number(r, prefix + what);
      if (std::isfinite(x)) into += x;
    };
    add(tp, "tp");
    add(fp, "fp");
    add(tn, "tn");
    add(fn, "fn");
  }
  std::string Accuracy() const { return n() > 0 ? FormatCell(100.0 * (tp + tn) / n(), 2) : "–"; }
  std::string Recall() const { return tp + fn > 0 ? FormatCell(100.0 * tp / (tp + fn), 2) : "–"; }
};

std::string ConfusionTable(const Confusion& c) {
  std::string out;
  out += "| predicted \\ actual | preempt | yield |\n| --- | ---: | ---: |\n";
  out += "| preempt | " + FormatCell(c.tp, 0) + " (TP) | " + FormatCell(c.fp, 0) + " (FP) |\n";
  out += "| yield | " + FormatCell(c.fn, 0) + " (FN) | " + FormatCell(c.tn, 0) + " (TN) |\n";
  return out;
}

// The groups of Table 2: the flow groups present, in the paper's order.
std::vector<std::string> FlowGroups(const std::vector<RunRecord>& records) {
  std::vector<std::string> out;
  for (const char* g : {"low", "medium", "high"}) {
    if (std::any_of(records.begin(), records.end(),
                    [&](const RunRecord& r) { return Get(r, "flow_group") == g; })) {
      out.push_back(g);
    }
  }
  return out;
}

// Percent of `part` in `whole`, "–" when whole is 0.
std::string Percent(int part, int whole) {
  return whole > 0 ? FormatCell(100.0 * part / whole, 0) : "–";
}

// The signal table (docs/metrics.md): per flow and planner, the phase of the turns and the
// travel time to the far line; empty when no run had a signal.
std::string SignalTable(const std::vector<std::string>& planners,
                        const std::vector<RunRecord>& records) {
  if (std::none_of(records.begin(), records.end(),
                   [](const RunRecord& r) { return Get(r, "signal") == "1"; })) {
    return {};
  }
  std::set<double> flows;
  for (const auto& r : records) {
    if (Get(r, "signal") == "1") flows.insert(Number(r, "flow_rate_vph"));
  }
  std::string out =
      "## Signal: phase of the turns\n\n"
      "Runs with a signal. Turns: runs in which the ego entered its first conflict zone; the "
      "phase is the signal's then (red includes the all-red). Far travel time: from t = 0 to "
      "the ego's reference point 50 m past the exit line D, timeouts censored at the run "
      "duration. Mean (SD); PET over the runs with a conflict.\n\n"
      "| flow [veh/h] | planner | runs | turns | green % | yellow % | red % | far travel time "
      "[s] | PET [s] | collisions |\n"
      "| ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const double flow : flows) {
    for (const auto& p : planners) {
      int runs = 0, turns = 0, green = 0, yellow = 0, red = 0, collisions = 0;
      std::vector<double> far, pet;
      for (const auto& r : records) {
        if (Get(r, "signal") != "1" || Get(r, "planner") != p ||
            Number(r, "flow_rate_vph") != flow) {
          continue;
        }
        ++runs;
        const std::string phase = Get(r, "turn_phase");
        green += phase == "green";
        yellow += phase == "yellow";
        red += phase == "red";
        collisions += Number(r, "collision") > 0.5;
        far.push_back(Number(r, "travel_time_far_s"));
        pet.push_back(Number(r, "pet_s"));
      }
      if (runs == 0) continue;
      turns = green + yellow + red;
      out += "| " + FormatCell(flow, 0) + " | " + p + " | " + std::to_string(runs) + " | " +
             std::to_string(turns) + " | " + Percent(green, turns) + " | " +
             Percent(yellow, turns) + " | " + Percent(red, turns) + " | " + MeanSd(far) + " | " +
             MeanSd(pet) + " | " + std::to_string(collisions) + " |\n";
    }
  }
  return out + "\n";
}

}  // namespace

std::string StudyTables(const StudySpec& spec, const std::vector<RunRecord>& all) {
  std::vector<RunRecord> records = all;
  std::sort(records.begin(), records.end(),
            [](const RunRecord& a, const RunRecord& b) { return a.id < b.id; });
  const std::vector<std::string> planners = PlannersOf(spec, records);
  const std::string ref = Reference(planners);
  std::string out = "# Study " + spec.name + "\n\n";
  out += "Base scenario `" + spec.scenario + "`, " + std::to_string(records.size()) + " runs";
  std::size_t expected =
      spec.cells.size() * static_cast<std::size_t>(spec.scenarios) * spec.planners.size();
  for (const auto& a : spec.sweep) expected *= a.values.size();
  if (records.size() != expected) out += " of " + std::to_string(expected) + " (partial)";
  out += ". Reference planner: " + ref + ".\n\n";

  // outcomes
  out +=
      "## Outcomes\n\n| planner | runs | completed | collisions | timeouts | errors | runs with "
      "PET < 1 s | severe conflicts (vehicles) | no conflict |\n"
      "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const auto& p : planners) {
    int runs = 0, completed = 0, collisions = 0, timeouts = 0, errors = 0, severe_runs = 0,
        no_conflict = 0;
    double severe = 0;
    for (const auto& r : records) {
      if (Get(r, "planner") != p) continue;
      ++runs;
      const std::string status = Get(r, "status");
      completed += status == "completed";
      timeouts += status == "timeout";
      errors += status == "error";
      collisions += Number(r, "collision") > 0.5;
      severe_runs += Number(r, "pet_s") < 1.0;
      no_conflict += Number(r, "no_conflict") > 0.5;
      if (std::isfinite(Number(r, "severe_conflicts"))) severe += Number(r, "severe_conflicts");
    }
    out += "| " + p + " | " + std::to_string(runs) + " | " + std::to_string(completed) + " | " +
           std::to_string(collisions) + " | " + std::to_string(timeouts) + " | " +
           std::to_string(errors) + " | " + std::to_string(severe_runs) + " | " +
           FormatCell(severe, 0) + " | " + std::to_string(no_conflict) + " |\n";
  }

  // Table 1
  out +=
      "\n## Table 1: intention prediction\n\n"
      "One record per (run, vehicle) for each vehicle that was a cooperation candidate in the "
      "cycle in which the ego entered its first conflict zone (docs/metrics.md). Positive "
      "class: preempt. Actual = the driver's own decision at commitment; the order-based "
      "outcome (who entered the conflict area first) beside it.\n\n";
  bool any_prediction = false;
  for (const auto& p : planners) {
    Confusion c, order;
    for (const auto& r : records) {
      if (Get(r, "planner") != p) continue;
      c.Add(r, "pred_");
      order.Add(r, "pred_order_");
    }
    if (c.n() == 0 && order.n() == 0) continue;
    any_prediction = true;
    out += "### " + p + "\n\n" + ConfusionTable(c) + "\nN = " + FormatCell(c.n(), 0) +
           ", accuracy " + c.Accuracy() + " %, recall " + c.Recall() +
           " %. Order-based outcome: N = " + FormatCell(order.n(), 0) + ", accuracy " +
           order.Accuracy() + " %, recall " + order.Recall() + " %.\n\n";
    if (!spec.sweep.empty()) {
      out += "By sweep point:\n\n| ";
      for (const auto& a : spec.sweep) out += a.column + " | ";
      out += "N | accuracy % | recall % | order N | order accuracy % | order recall % |\n|";
      for (std::size_t i = 0; i < spec.sweep.size() + 6; ++i) out += " --- |";
      out += "\n";
      std::map<std::vector<std::string>, std::pair<Confusion, Confusion>> by_point;
      std::vector<std::vector<std::string>> order_seen;
      for (const auto& r : records) {
        if (Get(r, "planner") != p) continue;
        std::vector<std::string> key;
        for (const auto& a : spec.sweep) key.push_back(Get(r, a.column));
        if (!by_point.count(key)) order_seen.push_back(key);
        by_point[key].first.Add(r, "pred_");
        by_point[key].second.Add(r, "pred_order_");
      }
      std::sort(order_seen.begin(), order_seen.end(),
                [](const std::vector<std::string>& a, const std::vector<std::string>& b) {
                  for (std::size_t i = 0; i < a.size(); ++i) {
                    const double x = std::strtod(a[i].c_str(), nullptr);
                    const double y = std::strtod(b[i].c_str(), nullptr);
                    if (x != y) return x < y;
                    if (a[i] != b[i]) return a[i] < b[i];
                  }
                  return false;
                });
      for (const auto& key : order_seen) {
        const auto& [pc, po] = by_point[key];
        out += "| ";
        for (const auto& v : key) out += v + " | ";
        out += FormatCell(pc.n(), 0) + " | " + pc.Accuracy() + " | " + pc.Recall() + " | " +
               FormatCell(po.n(), 0) + " | " + po.Accuracy() + " | " + po.Recall() + " |\n";
      }
      out += "\n";
    }
  }
  if (!any_prediction) out += "No planner of this study recorded predictions.\n\n";

  // Table 2
  out +=
      "## Table 2: PET, travel time and jerk by flow group\n\n"
      "Mean (SD). PET: the per-run minimum over vehicles with PET <= 8 s; runs with no "
      "conflict are left out. Travel time: timeouts censored at the run duration. Jerk: "
      "pooled signed 10 Hz samples (as the paper); its p-values compare per-run RMS jerk, "
      "with the pooled-sample rank-sum p in brackets. p: two-sided Wilcoxon rank-sum, and "
      "signed-rank over the paired scenarios after the slash.\n\n";
  for (const auto& group : FlowGroups(records)) {
    out += "### " + group + " flow\n\n| metric |";
    for (const auto& p : planners) out += " " + p + " |";
    for (const auto& p : planners) {
      if (p != ref) out += " p " + ref + " vs " + p + " |";
    }
    out += "\n|---|";
    for (std::size_t i = 0; i < planners.size() * 2 - 1; ++i) out += "---:|";
    out += "\n";
    // per planner: values by pair key
    const auto values = [&](const std::string& planner, const char* column) {
      std::map<std::string, double> v;
      for (const auto& r : records) {
        if (Get(r, "planner") == planner && Get(r, "flow_group") == group) {
          v[PairKey(r)] = Number(r, column);
        }
      }
      return v;
    };
    const auto list = [](const std::map<std::string, double>& m) {
      std::vector<double> v;
      for (const auto& [k, x] : m) v.push_back(x);
      return v;
    };
    const auto pooled_jerk = [&](const std::string& planner) {
      std::vector<double> v;
      for (const auto& r : records) {
        if (Get(r, "planner") == planner && Get(r, "flow_group") == group) {
          for (const auto& [t, j] : r.jerk) v.push_back(j);
        }
      }
      return v;
    };
    const auto row = [&](const std::string& label, const char* column, int decimals) {
      out += "| " + label + " |";
      for (const auto& p : planners) out += " " + MeanSd(list(values(p, column)), decimals) + " |";
      const auto a = values(ref, column);
      for (const auto& p : planners) {
        if (p == ref) continue;
        const auto b = values(p, column);
        out += " " + RankSumP(list(a), list(b)) + " / " + SignedRankP(a, b) + " |";
      }
      out += "\n";
    };
    row("PET [s]", "pet_s", 2);
    row("travel time [s]", "travel_time_s", 2);
    out += "| jerk [m/s³] |";
    for (const auto& p : planners) out += " " + MeanSd(pooled_jerk(p), 3) + " |";
    for (const auto& p : planners) {
      if (p == ref) continue;
      const auto a = values(ref, "jerk_rms");
      const auto b = values(p, "jerk_rms");
      out += " " + RankSumP(list(a), list(b)) + " / " + SignedRankP(a, b) + " [" +
             RankSumP(pooled_jerk(ref), pooled_jerk(p)) + "] |";
    }
    out += "\n";
    row("RMS jerk per run [m/s³]", "jerk_rms", 3);
    row("share of abs(jerk) > 1 m/s³", "jerk_share_over_1", 3);
    row("min TTC [s]", "ttc_min_s", 2);
    row("max deceleration [m/s²]", "max_decel_mps2", 2);
    row("max lateral acceleration [m/s²]", "max_lat_accel_mps2", 2);
    out += "| runs (no conflict) |";
    for (const auto& p : planners) {
      const auto pet = values(p, "pet_s");
      const auto nc = values(p, "no_conflict");
      int none = 0;
      for (const auto& [k, x] : nc) none += x > 0.5;
      out += " " + std::to_string(pet.size()) + " (" + std::to_string(none) + ") |";
    }
    for (const auto& p : planners) {
      if (p != ref) out += " |";
    }
    out += "\n\n";
  }
  out += SignalTable(planners, records);
  return out;
}

namespace {

std::string Escape(std::string_view s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Inline markdown: `code` only.
std::string Inline(std::string_view s) {
  std::string out;
  bool code = false;
  for (const char c : s) {
    if (c == '`') {
      out += code ? "</code>" : "<code>";
      code = !code;
    } else {
      out += Escape(std::string_view(&c, 1));
    }
  }
  if (code) out += "</code>";
  return out;
}

std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cur;
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '|' && line[i - 1] != '\\') {
      const auto b = cur.find_first_not_of(' ');
      const auto e = cur.find_last_not_of(' ');
      cells.push_back(b == std::string::npos ? "" : cur.substr(b, e - b + 1));
      cur.clear();
    } else if (line[i] != '\\' || i + 1 >= line.size() || line[i + 1] != '|') {
      cur += line[i];
    }
  }
  return cells;
}

// The subset of Markdown table.md uses: headings, tables, paragraphs.
std::string MarkdownToHtml(const std::string& md) {
  std::string out;
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start <= md.size()) {
    const std::size_t end = md.find('\n', start);
    lines.push_back(md.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  std::string paragraph;
  const auto flush = [&] {
    if (!paragraph.empty()) out += "<p>" + Inline(paragraph) + "</p>\n";
    paragraph.clear();
  };
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    if (l.rfind("#", 0) == 0) {
      flush();
      const std::size_t level = l.find_first_not_of('#');
      const std::string tag = "h" + std::to_string(std::min<std::size_t>(level, 6));
      out += "<" + tag + ">" + Inline(l.substr(std::min(level + 1, l.size()))) + "</" + tag + ">\n";
    } else if (l.rfind("|", 0) == 0) {
      flush();
      out += "<table>\n";
      bool header = true;
      for (; i < lines.size() && lines[i].rfind("|", 0) == 0; ++i) {
        const auto cells = Cells(lines[i]);
        const bool rule = !cells.empty() && cells[0].find("---") != std::string::npos;
        if (rule) continue;
        out += "<tr>";
        for (const auto& c : cells) {
          out += header ? "<th>" + Inline(c) + "</th>" : "<td>" + Inline(c) + "</td>";
        }
        out += "</tr>\n";
        header = false;
      }
      --i;
      out += "</table>\n";
    } else if (l.empty()) {
      flush();
    } else {
      paragraph += (paragraph.empty() ? "" : " ") + l;
    }
  }
  flush();
  return out;
}

}  // namespace

std::string StudyReportHtml(const StudySpec& spec, const std::vector<RunRecord>& records,
                            const std::string& table_md, const std::vector<std::string>& figures) {
  std::string out =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>turnlab "
      "study " +
      Escape(spec.name) +
      "</title>\n<style>\nbody{font-family:sans-serif;max-width:72em;margin:2em auto;padding:0 "
      "1em;color:#222}\ntable{border-collapse:collapse;margin:1em 0}\ntd,th{border:1px solid "
      "#bbb;padding:.25em .6em;text-align:right}\nth{background:#eee}\ntd:first-child,th:first-"
      "child{text-align:left}\nimg{max-width:100%;border:1px solid #ddd;margin:.5em "
      "0}\ncode{background:#f4f4f4;padding:0 .2em}\n</style>\n</head>\n<body>\n";
  out += MarkdownToHtml(table_md);
  out += "<h2>Figures</h2>\n";
  if (figures.empty())
    out +=
        "<p>No figures (run without <code>--no-figures</code>, with "
        "python3-matplotlib installed).</p>\n";
  for (const auto& f : figures) {
    out += "<figure><img src=\"figures/" + Escape(f) + "\" alt=\"" + Escape(f) + "\"><figcaption>" +
           Escape(f) + "</figcaption></figure>\n";
  }
  out += "<p>" + std::to_string(records.size()) +
         " run records; the data: <a href=\"results.csv\">results.csv</a>, <a "
         "href=\"timing.csv\">timing.csv</a>, <a href=\"samples.csv\">samples.csv</a>, <a "
         "href=\"cycles.csv\">cycles.csv</a>.</p>\n</body>\n</html>\n";
  return out;
}

}  // namespace turnlab::study
