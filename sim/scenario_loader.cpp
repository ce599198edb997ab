#include "sim/scenario_loader.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <system_error>
#include <utility>

#include "common/format.h"
#include "common/numbers.h"
#include "common/yaml_text.h"
#include "sim/yaml_keys.h"

namespace turnlab::sim {

std::string ScenarioDiagnostic::ToString() const {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": ";
  if (!field.empty()) {
    s += field;
    if (!value.empty()) s += " = " + value;
    s += ": ";
  }
  return s + message;
}

namespace {

// The first kShownDiagnostics problems, one per line, then how many more there are: a file with
// thousands of bad keys gets a message of bounded length (diagnostics() keeps them all).
constexpr std::size_t kShownDiagnostics = 50;
std::string JoinDiagnostics(const std::vector<ScenarioDiagnostic>& d) {
  std::string s;
  for (std::size_t i = 0; i < d.size() && i < kShownDiagnostics; ++i) {
    if (i > 0) s += "\n";
    s += d[i].ToString();
  }
  if (d.size() > kShownDiagnostics) {
    s += "\n(and " + std::to_string(d.size() - kShownDiagnostics) + " more problems)";
  }
  return s;
}

std::vector<ScenarioDiagnostic> NonEmpty(std::vector<ScenarioDiagnostic> d) {
  if (d.empty()) d.push_back({"<unknown>", 0, "", "", "invalid scenario"});
  return d;
}

}  // namespace

ScenarioError::ScenarioError(std::vector<ScenarioDiagnostic> diagnostics)
    : InputError(JoinDiagnostics(NonEmpty(diagnostics))),
      diagnostics_(NonEmpty(std::move(diagnostics))) {}

namespace {

// ---------------------------------------------------------------------------------------------
// small helpers

/// Optimal-string-alignment distance (Levenshtein plus adjacent transpositions).
int EditDistance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
      }
    }
  }
  return d[n][m];
}

/// The candidate closest to `word` if it is within edit distance 2 (ties: the first), else the
/// first candidate that is `word` plus a suffix such as a unit ("flow_rate" -> "flow_rate_vph"),
/// else "".
std::string Suggest(std::string_view word, const std::vector<std::string>& candidates) {
  std::string best;
  int best_d = 3;
  for (const auto& c : candidates) {
    const int dist = EditDistance(word, c);
    if (dist < best_d) {
      best_d = dist;
      best = c;
    }
  }
  if (!best.empty() || word.empty()) return best;
  for (const auto& c : candidates) {
    if (c.size() > word.size() + 1 && c.compare(0, word.size(), word) == 0 &&
        c[word.size()] == '_') {
      return c;
    }
  }
  return "";
}

std::string Join(const std::vector<std::string>& items, std::string_view sep) {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) s += sep;
    s += items[i];
  }
  return s;
}

/// "a number in [2.5, 5]" or, for integer fields, "an integer in [1, 6]".
std::string DescribeRange(const Range& r, bool integer) {
  std::string d = r.Describe();
  if (integer) {
    if (d == "a finite number") return "an integer";
    if (d.rfind("a number", 0) == 0) return "an integer" + d.substr(8);
  }
  return d;
}

/// Plain words YAML 1.1 read as booleans (rejected here: write true or false).
bool IsYaml11BoolWord(std::string_view s) {
  static const char* const kWords[] = {"yes", "no", "y", "n", "on", "off"};
  std::string lower(s);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const char* w : kWords) {
    if (lower == w) return true;
  }
  return false;
}

int LineOf(const YAML::Mark& m) { return m.is_null() || m.line < 0 ? 0 : m.line + 1; }

// ---------------------------------------------------------------------------------------------
// loading

/// What one load collects: diagnostics and the line of every field path seen.
struct LoadContext {
  std::string file;
  std::vector<ScenarioDiagnostic> diagnostics;
  std::map<std::string, int> lines;  // field path -> 1-based line of its key

  void Fail(int line, std::string field, std::string value, std::string message) {
    diagnostics.push_back({file, line, std::move(field), std::move(value), std::move(message)});
  }
  /// Line of `path`, else of its closest enclosing field or section that was seen, else 0.
  int LineFor(std::string path) const {
    while (!path.empty()) {
      if (const auto it = lines.find(path); it != lines.end()) return it->second;
      const std::size_t cut = path.find_last_of(".[");
      if (cut == std::string::npos) break;
      path.resize(cut);
    }
    return 0;
  }
};

class YamlReader;
template <class S>
void ReadExtras(S& /*section*/, YamlReader& /*reader*/) {}
void ReadExtras(world::TrafficParams& traffic, YamlReader& reader);

/// The loading visitor: reads the fields VisitFields lists from one YAML map; absent keys keep
/// their defaults; Finish() reports the keys nobody asked for.
class YamlReader {
 public:
  YamlReader(LoadContext& ctx, const YAML::Node& map, std::string prefix)
      : ctx_(ctx), prefix_(std::move(prefix)) {
    const KeyProblem problem = [&](int line, const std::string& name, std::string message) {
      ctx_.Fail(line, prefix_ + name, "", std::move(message));
    };
    for (MapKey& k : MapKeys(map, problem)) {
      entries_.push_back({std::move(k.value), std::move(k.name), k.line, k.bad});
    }
  }

  void operator()(const FieldInfo& f, double& x) {
    int line = 0;
    const YAML::Node* n = Take(f.name, line);
    if (n == nullptr) return;
    // a default of NaN means "drawn from the population": say how to get that
    ReadNumber(*n, line, Path(f.name), f.range, x,
               std::isnan(x) ? "; leave the key out to draw it from the population" : "");
  }

  void operator()(const FieldInfo& f, int& x) {
    int line = 0;
    const YAML::Node* n = Take(f.name, line);
    if (n == nullptr) return;
    const std::string path = Path(f.name);
    const std::string expected = DescribeRange(f.range, true);
    std::string text;
    if (!ScalarText(*n, line, path, expected, text)) return;
    long long value = 0;
    if (!ParseInteger(text, value)) {
      ctx_.Fail(line, path, text, "expected " + expected);
      return;
    }
    if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max() ||
        !f.range.Contains(static_cast<double>(value))) {
      ctx_.Fail(line, path, text, "expected " + expected);
      return;
    }
    x = static_cast<int>(value);
  }

  void operator()(const FieldInfo& f, bool& x) {
    int line = 0;
    const YAML::Node* n = Take(f.name, line);
    if (n == nullptr) return;
    const std::string path = Path(f.name);
    std::string text;
    if (!ScalarText(*n, line, path, "true or false", text)) return;
    if (text == "true" || text == "True" || text == "TRUE") {
      x = true;
    } else if (text == "false" || text == "False" || text == "FALSE") {
      x = false;
    } else {
      ctx_.Fail(line, path, text,
                IsYaml11BoolWord(text)
                    ? "expected true or false (YAML 1.1 words such as yes/no/on/off are not "
                      "accepted)"
                    : "expected true or false");
    }
  }

  void operator()(const FieldInfo& f, std::string& x) {
    int line = 0;
    const YAML::Node* n = Take(f.name, line);
    if (n == nullptr) return;
    const std::string path = Path(f.name);
    std::vector<std::string> choices;
    for (const auto c : f.choices) choices.emplace_back(c);
    const std::string expected =
        choices.empty() ? std::string("a string") : "one of " + Join(choices, ", ");
    if (!n->IsScalar()) {
      ctx_.Fail(line, path, "", "expected " + expected + ", got " + std::string(KindOf(*n)));
      return;
    }
    const std::string text = n->Scalar();
    if (!choices.empty() && std::find(choices.begin(), choices.end(), text) == choices.end()) {
      std::string message = "expected " + expected;
      if (const std::string near = Suggest(text, choices); !near.empty()) {
        message += " (did you mean " + near + "?)";
      }
      ctx_.Fail(line, path, text, message);
      return;
    }
    x = text;
  }

  template <class S>
  void Section(std::string_view name, std::string_view /*doc*/, S& sub) {
    int line = 0;
    const YAML::Node* n = Take(name, line);
    if (n == nullptr) return;
    const std::string path = Path(name);
    if (n->IsNull()) return;  // "section:" with nothing under it keeps every default
    if (!n->IsMap()) {
      ctx_.Fail(line, path, "",
                "expected a map of the section's fields, got " + std::string(KindOf(*n)));
      return;
    }
    YamlReader inner(ctx_, *n, path + ".");
    sub.VisitFields(inner);
    ReadExtras(sub, inner);
    inner.Finish();
  }

  /// Marks `name` as a known key; returns its value node (nullptr when absent) and the line of
  /// its key.
  const YAML::Node* Take(std::string_view name, int& line) {
    known_.emplace_back(name);
    for (auto& e : entries_) {
      if (e.name == name && !e.used) {
        e.used = true;
        line = e.line;
        ctx_.lines[Path(name)] = line;
        return &e.value;
      }
    }
    return nullptr;
  }

  /// Reads a finite number within `range` into x (x unchanged on failure).
  void ReadNumber(const YAML::Node& n, int line, const std::string& path, const Range& range,
                  double& x, std::string_view nan_hint = "") {
    const std::string expected = DescribeRange(range, false);
    std::string text;
    if (!ScalarText(n, line, path, expected, text)) return;
    double value = 0.0;
    switch (ParseNumber(text, value)) {
      case NumberParse::kNotANumber:
        ctx_.Fail(line, path, text, "expected " + expected);
        return;
      case NumberParse::kNonFinite:
        ctx_.Fail(
            line, path, text,
            "expected " + expected + " (NaN and infinity are not allowed)" + std::string(nan_hint));
        return;
      case NumberParse::kOk:
        break;
    }
    if (!range.Contains(value)) {
      ctx_.Fail(line, path, text, "expected " + expected);
      return;
    }
    x = value;
  }

  /// Reports every key that no Take() asked for.
  void Finish() {
    for (const auto& e : entries_) {
      if (e.used) continue;
      std::string message = "unknown key; ";
      if (const std::string near = Suggest(e.name, known_); !near.empty()) {
        message += "did you mean " + near + "? (expected one of " + Join(known_, ", ") + ")";
      } else {
        message += "expected one of " + Join(known_, ", ");
      }
      ctx_.Fail(e.line, prefix_ + e.name, "", message);
    }
  }

  LoadContext& context() { return ctx_; }
  std::string Path(std::string_view name) const { return prefix_ + std::string(name); }

 private:
  struct Entry {
    YAML::Node value;
    std::string name;
    int line = 0;
    bool used = false;
  };

  /// The text of a scalar that should hold a number or a word; reports a missing value, a
  /// sequence, a map or a quoted string.
  bool ScalarText(const YAML::Node& n, int line, const std::string& path,
                  const std::string& expected, std::string& text) {
    if (!n.IsScalar()) {
      ctx_.Fail(line, path, "", "expected " + expected + ", got " + std::string(KindOf(n)));
      return false;
    }
    if (!IsPlainScalarTag(n.Tag())) {  // "5" and !!str 5 are strings, not numbers or booleans
      ctx_.Fail(line, path, "\"" + n.Scalar() + "\"",
                "expected " + expected + ", got a quoted string");
      return false;
    }
    text = n.Scalar();
    return true;
  }

  LoadContext& ctx_;
  std::string prefix_;
  std::vector<Entry> entries_;
  std::vector<std::string> known_;
};

/// traffic.lane_shares (a sequence of numbers) and traffic.vehicles (a sequence of maps read
/// with ExplicitVehicle::VisitFields), which TrafficParams::VisitFields does not list.
void ReadExtras(world::TrafficParams& traffic, YamlReader& reader) {
  LoadContext& ctx = reader.context();
  int line = 0;
  if (const YAML::Node* n = reader.Take("lane_shares", line); n != nullptr && !n->IsNull()) {
    const std::string path = reader.Path("lane_shares");
    if (!n->IsSequence()) {
      ctx.Fail(line, path, "",
               "expected a sequence of numbers (one share per crossed lane), got " +
                   std::string(KindOf(*n)));
    } else {
      traffic.lane_shares.assign(n->size(), 0.0);
      for (std::size_t i = 0; i < n->size(); ++i) {
        const YAML::Node item = (*n)[i];
        const std::string item_path = path + "[" + std::to_string(i) + "]";
        const int item_line = LineOf(item.Mark()) > 0 ? LineOf(item.Mark()) : line;
        ctx.lines[item_path] = item_line;
        reader.ReadNumber(item, item_line, item_path, Range::Probability(), traffic.lane_shares[i]);
      }
    }
  }
  if (const YAML::Node* n = reader.Take("vehicles", line); n != nullptr && !n->IsNull()) {
    const std::string path = reader.Path("vehicles");
    if (!n->IsSequence()) {
      ctx.Fail(line, path, "",
               "expected a sequence of vehicles (maps), got " + std::string(KindOf(*n)));
    } else {
      traffic.vehicles.assign(n->size(), world::ExplicitVehicle{});
      for (std::size_t i = 0; i < n->size(); ++i) {
        const YAML::Node item = (*n)[i];
        const std::string item_path = path + "[" + std::to_string(i) + "]";
        const int item_line = LineOf(item.Mark()) > 0 ? LineOf(item.Mark()) : line;
        ctx.lines[item_path] = item_line;
        if (!item.IsMap()) {
          ctx.Fail(item_line, item_path, "",
                   "expected a map of vehicle fields, got " + std::string(KindOf(item)));
          continue;
        }
        YamlReader inner(ctx, item, item_path + ".");
        traffic.vehicles[i].VisitFields(inner);
        inner.Finish();
      }
    }
  }
}

/// Rules a run depends on that Scenario::Validate() does not state: listed vehicles start on
/// their simulated leg and do not overlap one another.
std::vector<std::string> ExplicitVehicleRules(const Scenario& s) {
  std::vector<std::string> errors;
  const auto& v = s.traffic.vehicles;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string prefix = "traffic.vehicles[" + std::to_string(i) + "].";
    if (v[i].distance_to_stop_line_m > s.intersection.approach_length_m) {
      errors.push_back(prefix +
                       "distance_to_stop_line_m = " + FormatG(v[i].distance_to_stop_line_m, 10) +
                       ": expected at most intersection.approach_length_m (" +
                       FormatG(s.intersection.approach_length_m, 10) + ")");
    }
  }
  // overlaps: each lane's vehicles sorted by distance, so only neighbours need comparing (n log
  // n for thousands of listed vehicles); each overlap is reported at the later-listed vehicle
  std::vector<std::size_t> order(v.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (v[a].lane != v[b].lane) return v[a].lane < v[b].lane;
    return v[a].distance_to_stop_line_m < v[b].distance_to_stop_line_m;
  });
  std::vector<std::pair<std::size_t, std::size_t>> overlaps;  // (later listed, earlier listed)
  for (std::size_t k = 1; k < order.size(); ++k) {
    const auto& front = v[order[k - 1]];
    const auto& back = v[order[k]];
    // front bumpers at distances d before the stop line; bodies extend `length` behind them
    if (front.lane == back.lane &&
        back.distance_to_stop_line_m - front.distance_to_stop_line_m < front.length_m) {
      overlaps.emplace_back(std::max(order[k - 1], order[k]), std::min(order[k - 1], order[k]));
    }
  }
  std::sort(overlaps.begin(), overlaps.end());
  for (const auto& [i, j] : overlaps) {
    errors.push_back("traffic.vehicles[" + std::to_string(i) + "].distance_to_stop_line_m = " +
                     FormatG(v[i].distance_to_stop_line_m, 10) + ": overlaps traffic.vehicles[" +
                     std::to_string(j) + "] in lane " + std::to_string(v[i].lane) +
                     "; expected the vehicles of a lane at least a vehicle length apart");
  }
  return errors;
}

/// Splits a validation message "path = value: rest" or "path: rest" into a diagnostic.
ScenarioDiagnostic FromValidationMessage(const LoadContext& ctx, const std::string& msg) {
  ScenarioDiagnostic d{ctx.file, 0, "", "", msg};
  const std::size_t colon = msg.find(": ");
  if (colon == std::string::npos) return d;
  const std::string head = msg.substr(0, colon);
  d.message = msg.substr(colon + 2);
  if (const std::size_t eq = head.find(" = "); eq != std::string::npos) {
    d.field = head.substr(0, eq);
    d.value = head.substr(eq + 3);
  } else {
    d.field = head;
  }
  d.line = ctx.LineFor(d.field);
  return d;
}

[[noreturn]] void Throw(std::vector<ScenarioDiagnostic> diagnostics) {
  // field problems in file order; those without a line last
  std::stable_sort(diagnostics.begin(), diagnostics.end(),
                   [](const ScenarioDiagnostic& a, const ScenarioDiagnostic& b) {
                     const int la = a.line > 0 ? a.line : std::numeric_limits<int>::max();
                     const int lb = b.line > 0 ? b.line : std::numeric_limits<int>::max();
                     return la < lb;
                   });
  throw ScenarioError(std::move(diagnostics));
}

}  // namespace

namespace {

// Parses `yaml` (one map of scenario fields) and reads the keys present onto `scenario`, then
// checks the cross-field rules; throws ScenarioError with every problem found.
void ReadScenarioText(Scenario& scenario, std::string_view yaml, LoadContext& ctx) {
  // parse one document (not LoadAll, which never returns on some invalid input)
  if (const int second = SecondDocumentLine(yaml); second > 0) {
    ctx.Fail(second, "", "", "expected one YAML document, found a second one");
    Throw(std::move(ctx.diagnostics));
  }
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    ctx.Fail(LineOf(e.mark), "", "", "invalid YAML: " + e.msg);
    Throw(std::move(ctx.diagnostics));
  }
  if (!root.IsDefined() || root.IsNull()) {
    ctx.Fail(1, "", "",
             "the scenario is empty; expected a map of scenario fields (see "
             "docs/scenario-format.md)");
    Throw(std::move(ctx.diagnostics));
  }
  if (!root.IsMap()) {
    ctx.Fail(
        LineOf(root.Mark()), "", "",
        "expected a map of scenario fields at the top level, got " + std::string(KindOf(root)));
    Throw(std::move(ctx.diagnostics));
  }

  // every field, with its type and range
  try {
    YamlReader reader(ctx, root, "");
    scenario.VisitFields(reader);
    reader.Finish();
  } catch (const YAML::Exception& e) {  // not expected: the reader only inspects nodes
    ctx.Fail(LineOf(e.mark), "", "", "invalid YAML: " + e.msg);
  }
  if (!ctx.diagnostics.empty()) Throw(std::move(ctx.diagnostics));

  // cross-field rules
  std::vector<std::string> errors = scenario.Validate();
  for (auto& e : ExplicitVehicleRules(scenario)) errors.push_back(std::move(e));
  for (const auto& e : errors) ctx.diagnostics.push_back(FromValidationMessage(ctx, e));
  if (!ctx.diagnostics.empty()) Throw(std::move(ctx.diagnostics));
}

}  // namespace

Scenario LoadScenarioText(std::string_view yaml, const std::string& source_name) {
  LoadContext ctx;
  ctx.file = source_name;
  Scenario scenario;
  scenario.name = std::filesystem::path(source_name).stem().string();
  scenario.source = source_name;
  ReadScenarioText(scenario, yaml, ctx);
  return scenario;
}

Scenario OverlayScenarioText(Scenario base, std::string_view yaml, const std::string& source_name) {
  LoadContext ctx;
  ctx.file = source_name;
  ReadScenarioText(base, yaml, ctx);
  return base;
}

Scenario LoadScenarioFile(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) {
    throw ScenarioError({{name, 0, "", "", "cannot open the scenario file: no such file"}});
  }
  if (std::filesystem::is_directory(status)) {
    throw ScenarioError({{name, 0, "", "", "cannot open the scenario file: it is a directory"}});
  }
  if (!std::filesystem::is_regular_file(status)) {  // a FIFO or a device would never end
    throw ScenarioError({{name, 0, "", "", "cannot open the scenario file: not a regular file"}});
  }
  std::ifstream in(path, std::ios::binary);
  if (!in.is_open()) {
    throw ScenarioError({{name, 0, "", "", "cannot open the scenario file: not readable"}});
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ScenarioError({{name, 0, "", "", "cannot read the scenario file"}});
  return LoadScenarioText(text.str(), name);
}

// ---------------------------------------------------------------------------------------------
// reference

namespace {

std::string EscapeCell(std::string_view s) {
  std::string out;
  for (const char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

/// `s` in backticks.
std::string Code(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  out.push_back('`');
  out.append(s);
  out.push_back('`');
  return out;
}

/// "[2.5, 5]", "(0, 40]", "> 0", ">= 0", "any".
std::string CompactRange(const Range& r) {
  const bool has_lo = std::isfinite(r.lo), has_hi = std::isfinite(r.hi);
  if (has_lo && has_hi) {
    return std::string(r.lo_open ? "(" : "[") + FormatG(r.lo, 10) + ", " + FormatG(r.hi, 10) +
           (r.hi_open ? ")" : "]");
  }
  if (has_lo) return std::string(r.lo_open ? "> " : ">= ") + FormatG(r.lo, 10);
  if (has_hi) return std::string(r.hi_open ? "< " : "<= ") + FormatG(r.hi, 10);
  return "any";
}

/// The reference visitor: one table per section, in visiting order.
class ReferenceWriter {
 public:
  struct Row {
    std::string path, type, unit, def, admissible, doc;
  };
  struct Table {
    std::string path, doc;
    std::vector<Row> rows;
  };

  ReferenceWriter() {
    tables_.push_back({"", "top level", {}});
    stack_.push_back(0);
  }

  void operator()(const FieldInfo& f, double& x) {
    Add(f, "number", std::isnan(x) ? "drawn" : FormatG(x, 10), CompactRange(f.range));
  }
  void operator()(const FieldInfo& f, int& x) {
    Add(f, "integer", std::to_string(x), CompactRange(f.range));
  }
  void operator()(const FieldInfo& f, bool& x) {
    Add(f, "boolean", x ? "true" : "false", "true, false");
  }
  void operator()(const FieldInfo& f, std::string& x) {
    std::vector<std::string> choices;
    for (const auto c : f.choices) choices.push_back(Code(c));
    const bool is_name = prefix_.empty() && f.name == "name";
    Add(f, "string", is_name ? "the file stem" : Code(x),
        choices.empty() ? "any" : Join(choices, ", "));
  }

  template <class S>
  void Section(std::string_view name, std::string_view doc, S& sub) {
    const std::string saved = prefix_;
    prefix_ += std::string(name);
    tables_.push_back({prefix_, std::string(doc), {}});
    stack_.push_back(tables_.size() - 1);
    prefix_ += ".";
    sub.VisitFields(*this);
    Extras(sub);
    stack_.pop_back();
    prefix_ = saved;
  }

  std::string Markdown() const {
    std::ostringstream os;
    for (const auto& t : tables_) {
      if (t.rows.empty()) continue;
      if (t.path.empty()) {
        os << "### Top level\n\n";
      } else {
        os << "### `" << t.path << "`: " << t.doc << "\n\n";
      }
      os << "| field | type | unit | default | admissible | description |\n";
      os << "| --- | --- | --- | --- | --- | --- |\n";
      for (const auto& r : t.rows) {
        os << "| `" << r.path << "` | " << r.type << " | " << (r.unit.empty() ? "-" : r.unit)
           << " | " << EscapeCell(r.def) << " | " << EscapeCell(r.admissible) << " | "
           << EscapeCell(r.doc) << " |\n";
      }
      os << "\n";
    }
    return os.str();
  }

 private:
  template <class S>
  void Extras(S& /*section*/) {}
  void Extras(world::TrafficParams& /*traffic*/) {
    AddRow({prefix_ + "lane_shares", "sequence of numbers", "", "[] (equal shares)",
            "one number in [0, 1] per crossed lane (lane 0 first), summing to 1",
            "share of flow_rate_vph on each crossed oncoming lane"});
    AddRow({prefix_ + "vehicles", "sequence of maps", "", "[]",
            "maps with the fields of `traffic.vehicles[i]`",
            "oncoming vehicles on the road at t = 0, listed explicitly"});
    const std::string saved = prefix_;
    prefix_ += "vehicles[i]";
    tables_.push_back({prefix_,
                       "one listed oncoming vehicle (traits left out are drawn from "
                       "traffic.driver like those of flow vehicles)",
                       {}});
    stack_.push_back(tables_.size() - 1);
    prefix_ += ".";
    world::ExplicitVehicle v;
    v.VisitFields(*this);
    stack_.pop_back();
    prefix_ = saved;
  }

  void Add(const FieldInfo& f, std::string type, std::string def, std::string admissible) {
    AddRow({prefix_ + std::string(f.name), std::move(type), std::string(f.unit), std::move(def),
            std::move(admissible), std::string(f.doc)});
  }
  void AddRow(Row r) { tables_[stack_.back()].rows.push_back(std::move(r)); }

  std::string prefix_;
  std::vector<Table> tables_;
  std::vector<std::size_t> stack_;
};

}  // namespace

namespace {

// ---------------------------------------------------------------------------------------------
// saving

/// `s` as a YAML double-quoted scalar (JSON escapes are valid YAML escapes).
std::string Quoted(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned char>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

/// The shortest decimal text that reads back as exactly x.
/// The saving visitor: `key: value` lines (block style, two spaces per level), or, with
/// `flow`, `key: value` pairs joined by ", " for a flow map. NaN doubles are left out.
class YamlWriter {
 public:
  explicit YamlWriter(int depth = 0, bool flow = false) : depth_(depth), flow_(flow) {}

  void operator()(const FieldInfo& f, double& x) {
    if (!std::isnan(x)) Put(f.name, FormatExact(x));
  }
  void operator()(const FieldInfo& f, int& x) { Put(f.name, std::to_string(x)); }
  void operator()(const FieldInfo& f, bool& x) { Put(f.name, x ? "true" : "false"); }
  void operator()(const FieldInfo& f, std::string& x) { Put(f.name, Quoted(x)); }

  template <class S>
  void Section(std::string_view name, std::string_view /*doc*/, S& sub) {
    out_ += Indent() + std::string(name) + ":\n";
    YamlWriter inner(depth_ + 1);
    sub.VisitFields(inner);
    inner.Extras(sub);
    out_ += inner.out_;
  }

  template <class S>
  void Extras(S& /*section*/) {}
  void Extras(world::TrafficParams& traffic) {
    if (!traffic.lane_shares.empty()) {
      std::vector<std::string> shares;
      for (const double x : traffic.lane_shares) shares.push_back(FormatExact(x));
      out_ += Indent() + "lane_shares: [" + Join(shares, ", ") + "]\n";
    }
    if (!traffic.vehicles.empty()) {
      out_ += Indent() + "vehicles:\n";
      for (auto& v : traffic.vehicles) {
        YamlWriter item(0, /*flow=*/true);
        v.VisitFields(item);
        out_ += Indent() + "  - {" + item.out_ + "}\n";
      }
    }
  }

  const std::string& text() const { return out_; }

 private:
  std::string Indent() const { return std::string(2 * static_cast<std::size_t>(depth_), ' '); }
  void Put(std::string_view key, const std::string& value) {
    if (flow_) {
      if (!out_.empty()) out_ += ", ";
      out_ += std::string(key) + ": " + value;
    } else {
      out_ += Indent() + std::string(key) + ": " + value + "\n";
    }
  }

  int depth_ = 0;
  bool flow_ = false;
  std::string out_;
};

}  // namespace

std::string SaveScenarioYaml(const Scenario& scenario) {
  Scenario copy = scenario;
  YamlWriter w;
  copy.VisitFields(w);
  return "# turnlab scenario (resolved): every field, as the run used it\n" + w.text();
}

std::string ScenarioReference() {
  Scenario s;
  ReferenceWriter w;
  s.VisitFields(w);
  return w.Markdown();
}

}  // namespace turnlab::sim
