// Loading and validating scenario files (YAML, docs/scenario-format.md).
//
// A scenario file is one YAML map whose keys are the fields listed by Scenario::VisitFields
// (sim/scenario.h): top-level fields and one nested map per section, down to the leaf fields
// of each parameter struct. Every key is optional (an absent key keeps the default), but every
// key present must be known, of the right type, finite and admissible; then the cross-field
// rules of Scenario::Validate() must hold. The loader never crashes on bad input: it throws a
// ScenarioError naming the file, the line, the field and what was expected.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "common/error.h"
#include "sim/scenario.h"

namespace turnlab::sim {

/// One problem found in a scenario file.
struct ScenarioDiagnostic {
  std::string file;     // source name (the path, or e.g. "<embedded>/default.yaml")
  int line = 0;         // 1-based; 0 when unknown
  std::string field;    // path of the field, e.g. "traffic.vehicles[2].speed_mps"; may be empty
  std::string value;    // the offending value as written, e.g. "-3.5"; may be empty
  std::string message;  // what was expected, e.g. "expected a number in [2.5, 5]"

  /// "FILE:LINE: FIELD = VALUE: MESSAGE", leaving out ":LINE" when the line is unknown,
  /// " = VALUE" when there is no value and "FIELD: " when there is no field.
  std::string ToString() const;
};

/// A scenario file that cannot be used. what() is the first diagnostic as
/// "FILE:LINE: FIELD: MESSAGE" (e.g. "s.yaml:12: intersection.lane_width_m = -3.5: expected a
/// number in [2.5, 5]"), followed by the other diagnostics, if any, one per line.
class ScenarioError : public InputError {
 public:
  /// `diagnostics` must not be empty.
  explicit ScenarioError(std::vector<ScenarioDiagnostic> diagnostics);

  /// The first (most precise) diagnostic.
  const std::string& file() const { return diagnostics_.front().file; }
  int line() const { return diagnostics_.front().line; }
  const std::string& field() const { return diagnostics_.front().field; }
  const std::string& message() const { return diagnostics_.front().message; }
  /// Every problem found, in file order for the field checks, then the cross-field rules.
  const std::vector<ScenarioDiagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<ScenarioDiagnostic> diagnostics_;
};

/// Reads and validates the scenario file at `path`. `name` defaults to the file stem and
/// `source` is set to the path. Throws ScenarioError when the file is missing or unreadable,
/// is not valid YAML, is empty, has an unknown key, a wrong type, a non-finite or out-of-range
/// number or a string that is not among the choices, or breaks a cross-field rule.
Scenario LoadScenarioFile(const std::filesystem::path& path);

/// As LoadScenarioFile for YAML text; `source_name` stands for the file in messages and in
/// Scenario::source, and its stem is the default name.
Scenario LoadScenarioText(std::string_view yaml, const std::string& source_name);

/// Reads the fields present in the YAML map `yaml` onto `base` (absent keys keep the values of
/// `base`), with the checks of LoadScenarioText, then the cross-field rules on the result.
/// Study files use it to override fields of a base scenario. Throws ScenarioError naming
/// `source_name`, the line in `yaml` and the field.
Scenario OverlayScenarioText(Scenario base, std::string_view yaml, const std::string& source_name);

/// The scenario as YAML text in the format LoadScenarioText reads: every field VisitFields lists
/// (doubles as the shortest text that reads back bit-identical), one nested map per
/// section, traffic.lane_shares and traffic.vehicles when not empty; traits of listed vehicles
/// left at NaN (drawn from the population) are left out, so they load back as drawn. Run
/// folders carry it as scenario.yaml (the resolved scenario of the run). `source` is not written.
std::string SaveScenarioYaml(const Scenario& scenario);

/// Markdown reference of every scenario field: for each section a table of the field path,
/// type, unit, default, admissible values and description, generated from a default Scenario
/// (so it cannot drift from the code). docs/scenario-format.md embeds it verbatim.
std::string ScenarioReference();

}  // namespace turnlab::sim
