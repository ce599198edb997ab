#include "study/study.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/file_name.h"
#include "common/format.h"
#include "common/numbers.h"
#include "common/random.h"
#include "common/yaml_text.h"
#include "eval/metrics.h"
#include "eval/tracking.h"
#include "peer/sumo_outputs.h"
#include "sim/embedded_scenarios.h"
#include "sim/scenario_loader.h"
#include "sim/simulation.h"
#include "sim/yaml_keys.h"

namespace turnlab::study {
using eval::ComputeMetrics;
using eval::ComputeTracking;
using eval::MetricsOptions;
using eval::RunMetrics;
using sim::EmbeddedScenarioNames;
using sim::LineOf;
using sim::LoadEmbeddedScenario;
using sim::LoadScenarioFile;
using sim::MapKey;
using sim::MapKeys;
using sim::OverlayScenarioText;
using sim::PlannerNames;
using sim::PlanRecord;
using sim::RunLog;
using sim::Scenario;
using sim::ScenarioDiagnostic;
using sim::ScenarioError;

namespace {

constexpr std::size_t kMaxCellName = 64;  // [bytes] of a cell name (run ids are file names)
constexpr double kMaxRuns = 100000;       // runs of one study, each a resolved scenario in memory

using Json = nlohmann::ordered_json;

// Collects the problems of one study file, as ScenarioError diagnostics.
struct StudyContext {
  std::string file;
  std::vector<ScenarioDiagnostic> problems;

  void Fail(int line, std::string field, std::string message) {
    problems.push_back({file, line, std::move(field), "", std::move(message)});
  }
  /// The keys of map `n` under the field prefix `prefix` (e.g. "set."); the keys that are not
  /// plain or repeat an earlier one are reported and left out.
  std::vector<MapKey> Keys(const YAML::Node& n, const std::string& prefix) {
    std::vector<MapKey> keys = MapKeys(n, [&](int line, const std::string& name, std::string m) {
      Fail(line, prefix + name, std::move(m));
    });
    keys.erase(std::remove_if(keys.begin(), keys.end(), [](const MapKey& k) { return k.bad; }),
               keys.end());
    return keys;
  }
  void ThrowIfAny() {
    if (problems.empty()) return;
    std::stable_sort(problems.begin(), problems.end(),
                     [](const ScenarioDiagnostic& a, const ScenarioDiagnostic& b) {
                       return (a.line > 0 ? a.line : 1 << 30) < (b.line > 0 ? b.line : 1 << 30);
                     });
    throw ScenarioError(problems);
  }
};

std::string FlowText(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

bool ReadString(StudyContext& ctx, const YAML::Node& n, const std::string& field,
                std::string& out) {
  if (!n.IsScalar() || n.Scalar().empty()) {
    ctx.Fail(LineOf(n), field, "expected a non-empty string");
    return false;
  }
  out = n.Scalar();
  return true;
}

bool ReadInt(StudyContext& ctx, const YAML::Node& n, const std::string& field, long long lo,
             long long hi, int& out) {
  long long v = 0;
  if (n.IsScalar() && IsPlainScalarTag(n.Tag()) && ParseInteger(n.Scalar(), v) && v >= lo &&
      v <= hi) {
    out = static_cast<int>(v);
    return true;
  }
  ctx.Fail(LineOf(n), field,
           "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return false;
}

bool ReadNumber(StudyContext& ctx, const YAML::Node& n, const std::string& field, double& out) {
  double v = 0.0;
  if (n.IsScalar() && IsPlainScalarTag(n.Tag()) && ParseNumber(n.Scalar(), v) == NumberParse::kOk) {
    out = v;
    return true;
  }
  ctx.Fail(LineOf(n), field, "expected a finite number");
  return false;
}

// A dotted scenario path: words of letters, digits and '_' separated by '.'.
bool ValidPath(const std::string& p) {
  if (p.empty() || p.front() == '.' || p.back() == '.') return false;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const char c = p[i];
    const bool word = std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    if (!word && !(c == '.' && p[i + 1] != '.')) return false;
  }
  return true;
}

// A map of dotted scenario paths to values: `set:` of the study or of a cell.
std::vector<FieldSetting> ReadSettings(StudyContext& ctx, const YAML::Node& n,
                                       const std::string& field) {
  std::vector<FieldSetting> out;
  if (!n.IsMap()) {
    ctx.Fail(LineOf(n), field, "expected a map of scenario field paths to values");
    return out;
  }
  for (const MapKey& k : ctx.Keys(n, field + ".")) {
    if (!ValidPath(k.name)) {
      ctx.Fail(k.line, field + "." + k.name,
               "expected a dotted scenario field path such as traffic.flow_rate_vph");
      continue;
    }
    out.push_back({k.name, FlowText(k.value), k.line});
  }
  return out;
}

// A map of dotted scenario paths to [lo, hi]: `draw:`.
std::vector<FieldDraw> ReadDraws(StudyContext& ctx, const YAML::Node& n, const std::string& field) {
  std::vector<FieldDraw> out;
  if (!n.IsMap()) {
    ctx.Fail(LineOf(n), field, "expected a map of scenario field paths to [lo, hi]");
    return out;
  }
  for (const MapKey& k : ctx.Keys(n, field + ".")) {
    const std::string f = field + "." + k.name;
    if (!ValidPath(k.name)) {
      ctx.Fail(k.line, f, "expected a dotted scenario field path");
      continue;
    }
    FieldDraw d{k.name, 0.0, 0.0, k.line};
    const YAML::Node& range = k.value;
    if (!range.IsSequence() || range.size() != 2) {
      ctx.Fail(LineOf(range), f, "expected [lo, hi], the range of a uniform draw");
      continue;
    }
    if (!ReadNumber(ctx, range[0], f + "[0]", d.lo) || !ReadNumber(ctx, range[1], f + "[1]", d.hi))
      continue;
    if (d.hi < d.lo) {
      ctx.Fail(LineOf(range), f, "expected lo <= hi");
      continue;
    }
    out.push_back(d);
  }
  return out;
}

// Rejects the keys of map `n` not in `known`.
void CheckKeys(StudyContext& ctx, const YAML::Node& n, const std::string& prefix,
               const std::vector<std::string>& known) {
  for (const MapKey& k : ctx.Keys(n, prefix)) {
    if (std::find(known.begin(), known.end(), k.name) != known.end()) continue;
    std::string list;
    for (const auto& name : known) list += (list.empty() ? "" : ", ") + name;
    ctx.Fail(k.line, prefix + k.name, "unknown key; expected one of: " + list);
  }
}

// Nested YAML text of the settings `fields` (dotted path -> flow value), and for each of its
// lines the setting it came from, so that an error in it can be traced to the study file.
struct OverlayText {
  std::string yaml;
  std::vector<const FieldSetting*> line_owner;  // per 1-based line - 1
};

OverlayText NestedYaml(const std::vector<FieldSetting>& fields) {
  // later settings of the same path win (run settings override cell and study settings)
  std::map<std::string, const FieldSetting*> last;
  std::vector<std::string> order;
  for (const auto& f : fields) {
    if (!last.count(f.path)) order.push_back(f.path);
    last[f.path] = &f;
  }
  std::sort(order.begin(), order.end());  // keeps sections together
  OverlayText out;
  std::vector<std::string> open;  // the sections open on the previous line
  for (const auto& path : order) {
    std::vector<std::string> parts;
    std::stringstream ss(path);
    for (std::string part; std::getline(ss, part, '.');) parts.push_back(part);
    std::size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common])
      ++common;
    open.resize(common);
    for (std::size_t i = common; i + 1 < parts.size(); ++i) {
      out.yaml += std::string(2 * i, ' ') + parts[i] + ":\n";
      out.line_owner.push_back(last[path]);
      open.push_back(parts[i]);
    }
    out.yaml +=
        std::string(2 * (parts.size() - 1), ' ') + parts.back() + ": " + last[path]->value + "\n";
    out.line_owner.push_back(last[path]);
  }
  return out;
}

}  // namespace

std::string_view FlowGroup(double flow_rate_vph) {
  if (flow_rate_vph <= 800.0) return "low";
  if (flow_rate_vph <= 1200.0) return "medium";
  return "high";
}

StudySpec LoadStudyText(std::string_view yaml, const std::string& source_name,
                        const std::filesystem::path& base_dir) {
  StudyContext ctx{source_name, {}};
  if (const int second = SecondDocumentLine(yaml); second > 0) {  // LoadAll may never return
    ctx.Fail(second, "", "expected one YAML document, found a second one");
    ctx.ThrowIfAny();
  }
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    ctx.Fail(e.mark.is_null() ? 0 : e.mark.line + 1, "", "invalid YAML: " + e.msg);
    ctx.ThrowIfAny();
  }
  if (!root.IsMap()) {
    ctx.Fail(1, "", "expected a map of study fields (see docs/studies.md)");
    ctx.ThrowIfAny();
  }
  CheckKeys(ctx, root, "",
            {"name", "scenario", "planners", "seed", "scenarios", "set", "draw", "cells", "sweep",
             "case"});

  StudySpec spec;
  spec.source = source_name;
  spec.text = std::string(yaml);
  spec.name = std::filesystem::path(source_name).stem().string();
  if (root["name"] && ReadString(ctx, root["name"], "name", spec.name) &&
      !IsPlainFileName(spec.name)) {  // the study folder's default name: never outside out/
    ctx.Fail(LineOf(root["name"]), "name", "expected " + std::string(kPlainFileNameRule));
  }
  if (!root["scenario"]) {
    ctx.Fail(0, "scenario", "missing: expected an embedded scenario name or a scenario file");
  } else if (ReadString(ctx, root["scenario"], "scenario", spec.scenario)) {
    const int line = LineOf(root["scenario"]);
    const auto names = EmbeddedScenarioNames();
    try {
      if (std::find(names.begin(), names.end(), spec.scenario) != names.end()) {
        spec.base = LoadEmbeddedScenario(spec.scenario);
      } else {
        const std::filesystem::path p = std::filesystem::path(spec.scenario).is_absolute()
                                            ? std::filesystem::path(spec.scenario)
                                            : base_dir / spec.scenario;
        spec.base = LoadScenarioFile(p);
      }
    } catch (const ScenarioError& e) {
      std::string known;
      for (const auto n : names) known += " " + std::string(n);
      ctx.Fail(line, "scenario",
               "cannot load the base scenario (embedded scenarios:" + known + "): " + e.what());
    }
  }

  std::vector<std::string> known_planners = PlannerNames();
  known_planners.emplace_back(peer::kSumoPeerName);  // SUMO's left-turner (docs/sumo.md)
  if (const YAML::Node p = root["planners"]; !p) {
    ctx.Fail(0, "planners", "missing: expected a list of planner names");
  } else if (!p.IsSequence() || p.size() == 0) {
    ctx.Fail(LineOf(p), "planners", "expected a non-empty list of planner names");
  } else {
    for (std::size_t i = 0; i < p.size(); ++i) {
      std::string name;
      const std::string f = "planners[" + std::to_string(i) + "]";
      if (!ReadString(ctx, p[i], f, name)) continue;
      if (std::find(known_planners.begin(), known_planners.end(), name) == known_planners.end()) {
        std::string list;
        for (const auto& k : known_planners) list += " " + k;
        ctx.Fail(LineOf(p[i]), f, "unknown planner " + name + "; expected one of" + list);
        continue;
      }
      if (std::find(spec.planners.begin(), spec.planners.end(), name) != spec.planners.end()) {
        ctx.Fail(LineOf(p[i]), f, "planner " + name + " is listed twice");
        continue;
      }
      spec.planners.push_back(name);
    }
  }
  if (root["seed"]) ReadInt(ctx, root["seed"], "seed", 0, 2147483647, spec.seed);
  if (root["scenarios"]) ReadInt(ctx, root["scenarios"], "scenarios", 1, 100000, spec.scenarios);
  if (root["set"]) spec.set = ReadSettings(ctx, root["set"], "set");
  if (root["draw"]) spec.draw = ReadDraws(ctx, root["draw"], "draw");

  if (const YAML::Node cells = root["cells"]; cells) {
    if (!cells.IsSequence() || cells.size() == 0) {
      ctx.Fail(LineOf(cells), "cells", "expected a non-empty list of cells");
    } else {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        const std::string f = "cells[" + std::to_string(i) + "]";
        const YAML::Node c = cells[i];
        if (!c.IsMap()) {
          ctx.Fail(LineOf(c), f, "expected a map with name, set and draw");
          continue;
        }
        CheckKeys(ctx, c, f + ".", {"name", "set", "draw"});
        StudyCell cell;
        cell.line = LineOf(c);
        if (!c["name"]) {
          ctx.Fail(LineOf(c), f + ".name", "missing: expected the cell's name");
        } else if (ReadString(ctx, c["name"], f + ".name", cell.name)) {
          const bool safe = std::all_of(cell.name.begin(), cell.name.end(), [](char ch) {
            return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
          });
          // run ids (CELL-pP-KKK-PLANNER) are file names: a bounded cell name keeps them unique
          if (!safe || cell.name.size() > kMaxCellName) {
            ctx.Fail(LineOf(c["name"]), f + ".name",
                     "expected 1 to " + std::to_string(kMaxCellName) + " letters, digits or _");
          }
          for (const auto& other : spec.cells) {
            if (other.name == cell.name) {
              ctx.Fail(LineOf(c["name"]), f + ".name", "cell " + cell.name + " is listed twice");
            }
          }
        }
        if (c["set"]) cell.set = ReadSettings(ctx, c["set"], f + ".set");
        if (c["draw"]) cell.draw = ReadDraws(ctx, c["draw"], f + ".draw");
        spec.cells.push_back(std::move(cell));
      }
    }
  }
  if (spec.cells.empty() && !root["cells"]) spec.cells.push_back({"all", {}, {}, 0});

  if (const YAML::Node sweep = root["sweep"]; sweep) {
    if (!sweep.IsMap()) {
      ctx.Fail(LineOf(sweep), "sweep", "expected a map of scenario field paths to value lists");
    } else {
      for (const MapKey& k : ctx.Keys(sweep, "sweep.")) {
        const std::string f = "sweep." + k.name;
        if (!ValidPath(k.name)) {
          ctx.Fail(k.line, f, "expected a dotted scenario field path");
          continue;
        }
        SweepAxis axis{k.name, k.name.substr(k.name.find_last_of('.') + 1), {}, k.line};
        if (!k.value.IsSequence() || k.value.size() == 0) {
          ctx.Fail(LineOf(k.value), f, "expected a non-empty list of values");
          continue;
        }
        for (const auto& v : k.value) axis.values.push_back(FlowText(v));
        spec.sweep.push_back(std::move(axis));
      }
      // columns must be unique: fall back to the whole path with '_' for clashing last parts
      for (auto& a : spec.sweep) {
        const auto clash = std::count_if(spec.sweep.begin(), spec.sweep.end(),
                                         [&](const SweepAxis& b) { return b.column == a.column; });
        if (clash > 1) std::replace(a.column.begin(), a.column.end(), '.', '_');
      }
      for (auto& a : spec.sweep) {
        if (a.column.find('.') != std::string::npos)
          std::replace(a.column.begin(), a.column.end(), '.', '_');
      }
    }
  }

  if (const YAML::Node c = root["case"]; c) {
    if (!c.IsMap()) {
      ctx.Fail(LineOf(c), "case", "expected {cell, scenario, planner}");
    } else {
      CheckKeys(ctx, c, "case.", {"cell", "scenario", "planner"});
      spec.figure_case.cell = spec.cells.empty() ? "" : spec.cells.front().name;
      if (c["cell"]) ReadString(ctx, c["cell"], "case.cell", spec.figure_case.cell);
      if (c["scenario"])
        ReadInt(ctx, c["scenario"], "case.scenario", 0, 100000, spec.figure_case.scenario);
      if (!c["planner"]) {
        ctx.Fail(LineOf(c), "case.planner", "missing: expected one of the study's planners");
      } else {
        ReadString(ctx, c["planner"], "case.planner", spec.figure_case.planner);
      }
      const auto cell_it =
          std::find_if(spec.cells.begin(), spec.cells.end(),
                       [&](const StudyCell& cell) { return cell.name == spec.figure_case.cell; });
      if (cell_it == spec.cells.end()) {
        ctx.Fail(LineOf(c), "case.cell", "expected the name of one of the study's cells");
      }
      if (spec.figure_case.scenario >= spec.scenarios) {
        ctx.Fail(
            LineOf(c), "case.scenario",
            "expected a scenario index below scenarios (" + std::to_string(spec.scenarios) + ")");
      }
      if (!spec.figure_case.planner.empty() &&
          std::find(spec.planners.begin(), spec.planners.end(), spec.figure_case.planner) ==
              spec.planners.end()) {
        ctx.Fail(LineOf(c), "case.planner", "expected one of the study's planners");
      }
    }
  }
  // the expansion holds every run in memory: bound it before it is attempted
  double run_count = static_cast<double>(spec.cells.size()) * spec.scenarios *
                     static_cast<double>(std::max<std::size_t>(spec.planners.size(), 1));
  for (const auto& a : spec.sweep) run_count *= static_cast<double>(a.values.size());
  if (run_count > kMaxRuns) {
    ctx.Fail(root["sweep"] ? LineOf(root["sweep"]) : LineOf(root["scenarios"]), "scenarios",
             "the study expands into " + FormatG(run_count, 6) + " runs (cells x scenarios x " +
                 "sweep points x planners); expected at most " + FormatG(kMaxRuns, 6) +
                 ": split it into several studies");
  }
  ctx.ThrowIfAny();
  return spec;
}

StudySpec LoadStudyFile(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw ScenarioError({{name, 0, "", "", "cannot open the study file: no such file"}});
  }
  if (!std::filesystem::is_regular_file(path, ec)) {  // a FIFO or a device would never end
    throw ScenarioError({{name, 0, "", "", "cannot open the study file: not a regular file"}});
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in.good() && !in.eof()) {
    throw ScenarioError({{name, 0, "", "", "cannot read the study file"}});
  }
  return LoadStudyText(text.str(), name, path.parent_path());
}

std::vector<StudyRun> ExpandStudy(const StudySpec& spec) {
  std::vector<StudyRun> runs;
  const RandomStream study_stream(static_cast<std::uint64_t>(spec.seed));
  // sweep points: every combination, the last axis fastest
  std::size_t points = 1;
  for (const auto& a : spec.sweep) points *= a.values.size();

  for (const StudyCell& cell : spec.cells) {
    for (int k = 0; k < spec.scenarios; ++k) {
      const std::string label = cell.name + "/" + std::to_string(k);
      RandomStream draws = study_stream.Fork("draws/" + label);
      const int seed =
          static_cast<int>(study_stream.Fork("seed/" + label).NextU64() % 2147483647ULL);
      // settings in increasing precedence: study set, study draws, cell set, cell draws;
      // each draw has its own stream, so adding a draw does not shift the others
      std::vector<FieldSetting> base_settings = spec.set;
      const auto add_draws = [&](const std::vector<FieldDraw>& list) {
        for (const FieldDraw& d : list) {
          RandomStream r = draws.Fork(d.path);
          base_settings.push_back({d.path, FormatG(r.Uniform(d.lo, d.hi), 6), d.line});
        }
      };
      add_draws(spec.draw);
      base_settings.insert(base_settings.end(), cell.set.begin(), cell.set.end());
      add_draws(cell.draw);
      for (std::size_t p = 0; p < points; ++p) {
        std::vector<FieldSetting> settings = base_settings;
        std::vector<std::pair<std::string, std::string>> swept;
        std::size_t rest = p;
        std::vector<std::size_t> pick(spec.sweep.size());
        for (std::size_t a = spec.sweep.size(); a-- > 0;) {
          pick[a] = rest % spec.sweep[a].values.size();
          rest /= spec.sweep[a].values.size();
        }
        for (std::size_t a = 0; a < spec.sweep.size(); ++a) {
          const SweepAxis& axis = spec.sweep[a];
          settings.push_back({axis.path, axis.values[pick[a]], axis.line});
          swept.emplace_back(axis.column, axis.values[pick[a]]);
        }
        Scenario resolved = spec.base;
        resolved.seed = seed;
        char name[64];
        std::snprintf(name, sizeof(name), "%s-%03d", cell.name.c_str(), k);
        resolved.name = name;
        if (!settings.empty()) {
          const OverlayText overlay = NestedYaml(settings);
          try {
            resolved = OverlayScenarioText(std::move(resolved), overlay.yaml, spec.source);
          } catch (const ScenarioError& e) {
            // point at the study setting the problem came from
            std::vector<ScenarioDiagnostic> d = e.diagnostics();
            for (auto& x : d) {
              const int l = x.line;
              const FieldSetting* owner = l >= 1 && l <= static_cast<int>(overlay.line_owner.size())
                                              ? overlay.line_owner[static_cast<std::size_t>(l - 1)]
                                              : nullptr;
              x.line = owner != nullptr ? owner->line : 0;
              x.message += " (in scenario " + std::string(name) + " of the study)";
            }
            throw ScenarioError(std::move(d));
          }
          resolved.seed = seed;  // the study owns the seed and the name
          resolved.name = name;
        }
        for (const std::string& planner : spec.planners) {
          StudyRun run;
          run.index = static_cast<int>(runs.size());
          run.cell = cell.name;
          run.scenario = k;
          run.point = static_cast<int>(p);
          run.planner = planner;
          char scenario_no[16];
          std::snprintf(scenario_no, sizeof(scenario_no), "%03d", k);
          run.id = cell.name + (points > 1 ? "-p" + std::to_string(p) : std::string()) + "-" +
                   scenario_no + "-" + planner;
          run.resolved = resolved;
          // a peer drives its own ego: the scenario keeps its planner (scenario.yaml stays valid)
          if (!IsPeer(planner)) run.resolved.planner.name = planner;
          run.swept = swept;
          runs.push_back(std::move(run));
        }
      }
    }
  }
  return runs;
}

bool IsPeer(std::string_view planner) { return planner == peer::kSumoPeerName; }

std::vector<StudyRun> ShardOf(std::vector<StudyRun> runs, int shard, int count) {
  if (count < 1 || shard < 1 || shard > count) {
    throw std::invalid_argument("shard " + std::to_string(shard) + "/" + std::to_string(count) +
                                ": expected 1 <= I <= N");
  }
  std::vector<StudyRun> out;
  for (auto& r : runs) {
    if (r.index % count == shard - 1) out.push_back(std::move(r));
  }
  return out;
}

namespace {

// A results.csv cell: 6 significant digits, "nan" for a missing (non-finite) value.
std::string ResultValue(double x) { return std::isfinite(x) ? FormatG(x, 6) : "nan"; }

const std::string* Column(const RunRecord& r, std::string_view name) {
  for (const auto& [k, v] : r.row) {
    if (k == name) return &v;
  }
  return nullptr;
}

std::string CsvField(const std::string& v) {
  if (v.find_first_of(",\"\n") == std::string::npos) return v;
  std::string out = "\"";
  for (const char c : v) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

void SortById(std::vector<RunRecord>& records) {
  std::sort(records.begin(), records.end(),
            [](const RunRecord& a, const RunRecord& b) { return a.id < b.id; });
}

// The row's leading columns: which run this is.
std::vector<std::pair<std::string, std::string>> IdentityColumns(const StudyRun& run) {
  const Scenario& s = run.resolved;
  std::vector<std::pair<std::string, std::string>> row = {
      {"run_id", run.id},
      {"scenario", s.name},
      {"cell", run.cell},
      {"seed", std::to_string(s.seed)},
      {"flow_rate_vph", ResultValue(s.traffic.flow_rate_vph)},
      {"flow_group", std::string(FlowGroup(s.traffic.flow_rate_vph))},
      {"planner", run.planner},
  };
  for (const auto& [column, value] : run.swept) row.emplace_back(column, value);
  return row;
}

}  // namespace

RunRecord MakeRunRecord(const StudyRun& run, const RunLog& log) {
  RunRecord r;
  r.id = run.id;
  r.row = IdentityColumns(run);
  r.row.emplace_back("status", std::string(ToString(log.status)));
  const RunMetrics m = ComputeMetrics(log);
  for (const auto& [name, value, count] : m.Columns()) {
    // wall times are not reproducible: they go to timing.csv, not results.csv
    const bool wall_time = name.size() > 3 && name.compare(name.size() - 3, 3, "_ms") == 0;
    if (wall_time) {
      r.timing.emplace_back(name, value);
    } else {
      r.row.emplace_back(name, ResultValue(value));
    }
  }
  // tracking error of executed vs planned motion and the drivability agreement (docs/tracking.md)
  for (const auto& [name, value] : ComputeTracking(log).Columns()) {
    r.row.emplace_back(name == "samples" ? "tracking_samples" : name, ResultValue(value));
  }
  // the signal's columns last, so that studies without one keep every earlier column
  r.row.emplace_back("signal", log.scenario.signal.enabled ? "1" : "0");
  r.row.emplace_back("turn_phase", m.turn_phase);
  for (const auto& [name, value, count] : m.SignalColumns()) {
    r.row.emplace_back(name, ResultValue(value));
  }
  const double dt = 1.0 / MetricsOptions{}.jerk_rate_hz;
  for (std::size_t i = 0; i < m.jerk_samples.size(); ++i) {
    r.jerk.emplace_back(static_cast<double>(i) * dt, m.jerk_samples[i]);
  }
  // oncoming vehicles in each cycle's snapshot: the vehicles recorded at the planning instant
  std::size_t vi = 0;
  for (const PlanRecord& p : log.plans) {
    while (vi < log.vehicles.size() && log.vehicles[vi].t < p.t - 1e-6) ++vi;
    int vehicles = 0;
    for (std::size_t k = vi; k < log.vehicles.size() && log.vehicles[k].t < p.t + 1e-6; ++k) {
      ++vehicles;
    }
    const int candidates = static_cast<int>(
        std::count_if(p.result.candidates.begin(), p.result.candidates.end(),
                      [](const planner::CandidateRecord& c) { return c.vehicle_id != 0; }));
    r.cycles.push_back({vehicles, p.result.solve_time_ms, candidates});
  }
  return r;
}

RunRecord FailedRunRecord(const StudyRun& run, const std::string& message) {
  RunRecord r;
  r.id = run.id;
  r.row = IdentityColumns(run);
  r.row.emplace_back("status", "error");
  r.row.emplace_back("message", message);
  return r;
}

std::string RecordJson(const RunRecord& record) {
  Json j;
  j["id"] = record.id;
  Json row = Json::object();
  for (const auto& [k, v] : record.row) row[k] = v;
  j["row"] = row;
  Json timing = Json::object();
  for (const auto& [k, v] : record.timing) timing[k] = v;
  j["timing"] = timing;
  Json jerk = Json::array();
  for (const auto& [t, v] : record.jerk) jerk.push_back({t, v});
  j["jerk"] = jerk;
  Json cycles = Json::array();
  for (const CycleRecord& c : record.cycles) cycles.push_back({c.vehicles, c.ms, c.candidates});
  j["cycles"] = cycles;
  return j.dump() + "\n";
}

RunRecord ParseRecordJson(std::string_view text, const std::string& source) {
  RunRecord r;
  try {
    const Json j = Json::parse(text);
    r.id = j.at("id").get<std::string>();
    for (const auto& [k, v] : j.at("row").items()) r.row.emplace_back(k, v.get<std::string>());
    for (const auto& [k, v] : j.at("timing").items()) r.timing.emplace_back(k, v.get<double>());
    for (const auto& p : j.at("jerk"))
      r.jerk.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
    for (const auto& p : j.at("cycles")) {
      // records written before the candidates were counted hold (vehicles, ms)
      r.cycles.push_back(
          {p.at(0).get<int>(), p.at(1).get<double>(), p.size() > 2 ? p.at(2).get<int>() : 0});
    }
  } catch (const Json::exception& e) {
    throw std::runtime_error(source + ": not a run record of a study (" + e.what() + ")");
  }
  return r;
}

std::string ResultsCsv(std::vector<RunRecord> records) {
  SortById(records);
  // the union of the columns, in the order they first appear
  std::vector<std::string> columns;
  for (const auto& r : records) {
    for (const auto& [k, v] : r.row) {
      if (std::find(columns.begin(), columns.end(), k) == columns.end()) columns.push_back(k);
    }
  }
  std::string out;
  for (std::size_t i = 0; i < columns.size(); ++i) out += (i ? "," : "") + columns[i];
  out += "\n";
  for (const auto& r : records) {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      const std::string* v = Column(r, columns[i]);
      out += (i ? "," : "") + (v ? CsvField(*v) : std::string());
    }
    out += "\n";
  }
  return out;
}

std::string TimingCsv(std::vector<RunRecord> records) {
  SortById(records);
  std::vector<std::string> columns;
  for (const auto& r : records) {
    for (const auto& [k, v] : r.timing) {
      if (std::find(columns.begin(), columns.end(), k) == columns.end()) columns.push_back(k);
    }
  }
  std::string out = "run_id,planner";
  for (const auto& c : columns) out += "," + c;
  out += "\n";
  for (const auto& r : records) {
    const std::string* planner = Column(r, "planner");
    out += r.id + "," + (planner ? *planner : "");
    for (const auto& c : columns) {
      const auto it = std::find_if(r.timing.begin(), r.timing.end(),
                                   [&](const auto& kv) { return kv.first == c; });
      out += "," + (it == r.timing.end() ? std::string() : ResultValue(it->second));
    }
    out += "\n";
  }
  return out;
}

std::string SamplesCsv(std::vector<RunRecord> records) {
  SortById(records);
  std::string out = "run_id,planner,flow_group,kind,x,y\n";
  for (const auto& r : records) {
    const std::string* planner = Column(r, "planner");
    const std::string* group = Column(r, "flow_group");
    const std::string head = r.id + "," + (planner ? *planner : "") + "," + (group ? *group : "");
    for (const auto& [t, j] : r.jerk) {
      out += head + ",jerk," + ResultValue(t) + "," + ResultValue(j) + "\n";
    }
  }
  return out;
}

std::string CyclesCsv(std::vector<RunRecord> records) {
  SortById(records);
  std::string out = "run_id,planner,flow_group,vehicles,ms,candidates\n";
  for (const auto& r : records) {
    const std::string* planner = Column(r, "planner");
    const std::string* group = Column(r, "flow_group");
    const std::string head = r.id + "," + (planner ? *planner : "") + "," + (group ? *group : "");
    for (const CycleRecord& c : r.cycles) {
      out += head + "," + std::to_string(c.vehicles) + "," + ResultValue(c.ms) + "," +
             std::to_string(c.candidates) + "\n";
    }
  }
  return out;
}

}  // namespace turnlab::study
