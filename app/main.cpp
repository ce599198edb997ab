// The turnlab command line. Exit status: 0 success, 1 a run that failed inside (status
// "error"), 2 bad input (scenario file, flags).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "sim/embedded_scenarios.h"
#include "sim/outputs.h"
#include "sim/scenario_loader.h"
#include "sim/simulation.h"

namespace turnlab::app {
namespace {

constexpr int kExitRunError = 1;
constexpr int kExitBadInput = 2;

struct RunFlags {
  std::string scenario;
  std::optional<std::string> planner;
  std::optional<int> seed;
  std::optional<double> duration;
  std::string out;
};

// Applies command-line overrides to a loaded scenario; bad values are bad input.
void ApplyOverrides(sim::Scenario& s, const RunFlags& f) {
  if (f.planner) s.planner.name = *f.planner;
  if (f.seed) s.seed = *f.seed;
  if (f.duration) s.duration_s = *f.duration;
  const auto names = sim::PlannerNames();
  if (std::find(names.begin(), names.end(), s.planner.name) == names.end()) {
    std::string known;
    for (const auto& n : names) known += " " + n;
    throw std::invalid_argument("--planner " + s.planner.name + ": expected one of" + known);
  }
  if (const auto errors = s.Validate(); !errors.empty()) {
    throw std::invalid_argument("after command-line overrides: " + errors.front());
  }
}

int RunAndWrite(const sim::Scenario& scenario, const std::filesystem::path& out) {
  const sim::RunLog log = sim::RunScenario(scenario);
  const auto files = sim::WriteRunOutputs(log, out);
  const sim::TimingStats timing = sim::PlannerTiming(log);
  std::printf("%s: %s (%s) with planner %s, seed %d, %.1f s simulated\n", scenario.name.c_str(),
              std::string(sim::ToString(log.status)).c_str(), log.message.c_str(),
              log.planner.c_str(), scenario.seed, log.end_time);
  if (log.travel_time >= 0.0) std::printf("  travel time %.2f s\n", log.travel_time);
  std::printf("  planner: %d cycles, median %.3f ms, p99 %.3f ms, max %.3f ms\n", timing.cycles,
              timing.median_ms, timing.p99_ms, timing.max_ms);
  std::printf("  outputs in %s:", out.string().c_str());
  for (const auto& f : files) std::printf(" %s", f.filename().string().c_str());
  std::printf("\n");
  return log.status == sim::RunStatus::kError ? kExitRunError : 0;
}

int Main(int argc, char** argv) {
  CLI::App app{"turnlab: a physics-backed testbed for unprotected left-turn planners"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show help for every subcommand");

  RunFlags run_flags;
  CLI::App* run = app.add_subcommand("run", "Simulate a scenario and write its outputs");
  run->add_option("scenario", run_flags.scenario, "Scenario file (YAML)")->required();
  run->add_option("--planner", run_flags.planner, "Planner, overriding the scenario's");
  run->add_option("--seed", run_flags.seed, "Seed, overriding the scenario's")
      ->check(CLI::Range(0, 2147483647));
  run->add_option("--duration", run_flags.duration, "Simulated seconds before a timeout")
      ->check(CLI::Range(1.0, 3600.0));
  run->add_option("--out", run_flags.out, "Output folder (default out/<scenario name>)");

  std::string validate_path;
  CLI::App* validate = app.add_subcommand("validate", "Check a scenario file and exit");
  validate->add_option("scenario", validate_path, "Scenario file (YAML)")->required();

  std::string demo_out = "out/demo";
  CLI::App* demo =
      app.add_subcommand("demo", "Run the embedded default scenario (medium-flow left turn)");
  demo->add_option("--out", demo_out, "Output folder")->capture_default_str();

  CLI::App* reference = app.add_subcommand(
      "scenario-reference", "Print the reference of every scenario field (Markdown)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help or the error
    return code == 0 ? 0 : kExitBadInput;
  }

  try {
    if (*run) {
      sim::Scenario scenario = sim::LoadScenarioFile(run_flags.scenario);
      ApplyOverrides(scenario, run_flags);
      const std::filesystem::path out = run_flags.out.empty()
                                            ? std::filesystem::path("out") / scenario.name
                                            : std::filesystem::path(run_flags.out);
      return RunAndWrite(scenario, out);
    }
    if (*validate) {
      const sim::Scenario s = sim::LoadScenarioFile(validate_path);
      std::printf(
          "%s: valid scenario \"%s\" (seed %d, %.0f s, planner %s, %g veh/h, %zu listed "
          "vehicles)\n",
          validate_path.c_str(), s.name.c_str(), s.seed, s.duration_s, s.planner.name.c_str(),
          s.traffic.flow_rate_vph, s.traffic.vehicles.size());
      return 0;
    }
    if (*demo) {
      const sim::Scenario scenario = sim::LoadScenarioText(
          sim::EmbeddedScenario("default"), "<embedded>/assets/scenarios/default.yaml");
      const int code = RunAndWrite(scenario, demo_out);
      std::printf("demo outputs: %s/summary.json, tracks.csv, ego.csv, drivers.csv, plans.jsonl\n",
                  demo_out.c_str());
      return code;
    }
    if (*reference) {
      std::fputs(sim::ScenarioReference().c_str(), stdout);
      return 0;
    }
  } catch (const sim::ScenarioError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitRunError;
  }
  return 0;
}

}  // namespace
}  // namespace turnlab::app

int main(int argc, char** argv) { return turnlab::app::Main(argc, argv); }
