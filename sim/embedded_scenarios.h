// The scenario files of assets/scenarios/, compiled into the library so that `turnlab demo`
// and the tests run from any working directory. The text is copied from the asset files when
// CMake configures (sim/CMakeLists.txt), and configure re-runs whenever one of them changes:
// the asset file stays the single source.
#pragma once

#include <string_view>
#include <vector>

#include "sim/scenario.h"

namespace turnlab::sim {

/// Names of the embedded scenarios (the stems of assets/scenarios/*.yaml, e.g. "default",
/// "dense_platoon", "low_flow"), sorted.
std::vector<std::string_view> EmbeddedScenarioNames();

/// The YAML text of the embedded scenario `name`. Throws std::out_of_range naming the known
/// scenarios when there is none of that name.
std::string_view EmbeddedScenario(std::string_view name);

/// Loads and validates the embedded scenario `name` (LoadScenarioText with the source name
/// "<embedded>/NAME.yaml"). Throws std::out_of_range for an unknown name and ScenarioError
/// (sim/scenario_loader.h) if the text is invalid.
Scenario LoadEmbeddedScenario(std::string_view name);

}  // namespace turnlab::sim
