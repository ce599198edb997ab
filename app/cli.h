// Shared pieces of the turnlab command line. Each group of subcommands lives in its own file
// and registers itself on the CLI11 app; the one it parses sets `action`, which main() runs,
// mapping exceptions to exit codes: 2 for bad input (scenario files, CSVs, flags), 1 for a
// failure inside a run.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <string>

#include "common/error.h"
#include "sim/scenario.h"

namespace turnlab::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitRunError = 1;
inline constexpr int kExitBadInput = 2;

/// A flag or argument a user must fix; main() prints the message and exits 2.
class BadInput : public InputError {
 public:
  using InputError::InputError;
};

using Action = std::function<int()>;

/// The scenario a command names: embedded:NAME for a built-in scenario (so a binary alone runs
/// one), else a file (app/run_commands.cpp).
sim::Scenario LoadScenarioArgument(const std::string& argument);

/// run, validate, demo, scenario-reference (app/run_commands.cpp).
void AddRunCommands(CLI::App& app, Action& action);
void AddDataCommands(CLI::App& app, Action& action);
/// data import, intent eval (app/real_data_commands.cpp).
void AddImportCommand(CLI::App& data, Action& action);
void AddIntentCommands(CLI::App& app, Action& action);
/// study, study merge, track, track merge (app/study_commands.cpp).
void AddStudyCommands(CLI::App& app, Action& action);
/// score RUN_DIR (app/score_commands.cpp).
void AddScoreCommands(CLI::App& app, Action& action);
/// peer sumo SCENARIO (app/peer_commands.cpp).
void AddPeerCommands(CLI::App& app, Action& action);

}  // namespace turnlab::app
