// turnlab run / validate / demo / scenario-reference.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "app/cli.h"
#include "app/render_flags.h"
#include "common/atomic_file.h"
#include "eval/metrics.h"
#include "logs/outputs.h"
#include "planner/path_speed_profile.h"
#include "sim/embedded_scenarios.h"
#include "sim/planner_plugin.h"
#include "sim/scenario_loader.h"
#include "sim/simulation.h"

namespace turnlab::app {
namespace {

struct RunFlags {
  std::string scenario;
  std::optional<std::string> planner;
  std::string planner_lib;  // a planner plug-in (docs/plugins.md), run as the planner "plugin"
  std::optional<int> seed;
  std::optional<double> duration;
  std::string out;
  RenderFlags render;  // --video, --frames, --camera, --size, --fps
};

std::string Join(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

std::string EmbeddedNames() {
  std::vector<std::string> names;
  for (const auto n : sim::EmbeddedScenarioNames())
    names.emplace_back("embedded:" + std::string(n));
  return Join(names, ", ");
}

// Applies command-line overrides to a loaded scenario; bad values are bad input.
void ApplyOverrides(sim::Scenario& s, const RunFlags& f) {
  if (!f.planner_lib.empty()) {
    if (f.planner && *f.planner != "plugin") {
      throw BadInput("--planner " + *f.planner +
                     " with --planner-lib: the plug-in runs as the planner plugin");
    }
    sim::LoadPlannerPlugin(f.planner_lib);
    s.planner.name = "plugin";
  }
  if (f.planner) s.planner.name = *f.planner;
  if (f.seed) s.seed = *f.seed;
  if (f.duration) s.duration_s = *f.duration;
  const auto names = sim::PlannerNames();
  if (std::find(names.begin(), names.end(), s.planner.name) == names.end()) {
    throw BadInput("--planner " + s.planner.name + ": expected one of " + Join(names, ", "));
  }
  if (const auto errors = s.Validate(); !errors.empty()) {
    throw BadInput("after command-line overrides: " + errors.front());
  }
  // the planner can be built (its options and a user's conflict-point models): exit 2, not 1
  sim::MakePlanner(s.planner.name, s, sim::MakeIntersection(s));
}

// Simulates `scenario`, writes its outputs and scene.json into `out`, and renders them from the
// folder (logs::ReadRunFolder) when `render` asks for a video or frames.
int RunAndWrite(const sim::Scenario& scenario, const std::filesystem::path& out,
                const RenderFlags& render = {}) {
  if (render.wanted()) {  // bad render flags are bad input before anything is simulated
    ParseFps(render.fps);
    ParseRenderOptions(render, sim::MakeIntersection(scenario));
  }
  const sim::RunLog log = sim::RunScenario(scenario);
  std::filesystem::create_directories(out);
  WriteFileAtomic(out / "scene.json", logs::SceneJson(scenario));
  auto files = logs::WriteRunOutputs(log, out);
  files.insert(files.begin(), out / "scene.json");
  const eval::TimingStats timing = eval::PlannerTiming(log);
  std::printf("%s: %s (%s) with planner %s, seed %d, %.1f s simulated\n", scenario.name.c_str(),
              std::string(sim::ToString(log.status)).c_str(), log.message.c_str(),
              log.planner.c_str(), scenario.seed, log.end_time);
  if (log.travel_time >= 0.0) std::printf("  travel time %.2f s\n", log.travel_time);
  std::printf("  planner: %d cycles, median %.3f ms, p99 %.3f ms, max %.3f ms\n", timing.cycles,
              timing.median_ms, timing.p99_ms, timing.max_ms);
  std::printf("  outputs in %s:", out.string().c_str());
  for (const auto& f : files) std::printf(" %s", f.filename().string().c_str());
  std::printf("\n");
  const int code = log.status == sim::RunStatus::kError ? kExitRunError : kExitOk;
  if (!render.wanted()) return code;
  if (log.ego.empty()) {
    std::fprintf(stderr, "error: nothing to render: the run recorded no ego state\n");
    return kExitRunError;
  }
  std::fflush(stdout);
  return std::max(code, RenderRunFolder(out, render));
}

// `turnlab free-flow`: the scenario with no oncoming traffic; the least time from the ego's start
// to the exit line along the nominal turn (planner/path_speed_profile.h, MinimumTime: v_max,
// a_lat,max, a_max and a_min of planner.icmp.speed.limits, no jerk bound), then each shipped
// planner's travel time and its ratio to that least time.
int FreeFlow(sim::Scenario scenario) {
  scenario.traffic.flow_rate_vph = 0.0;
  scenario.traffic.vehicles.clear();
  const world::Intersection x = sim::MakeIntersection(scenario);
  const planner::SpeedLimits& lim = scenario.planner.icmp.speed.limits;
  const double start_s = x.ego_stop_line_s() - scenario.ego.distance_to_stop_line_m;
  const double t_min =
      planner::MinimumTime(x.nominal_path(), start_s, x.exit_line_s(), scenario.ego.speed_mps,
                           {lim.v_max, lim.a_lat_max, lim.a_max, -lim.a_min});
  std::printf(
      "free flow of \"%s\": %.1f m from the start to the exit line at %.1f m/s\n"
      "  least time %.2f s (v <= %g m/s, a_lat <= %g m/s^2, a in [%g, %g] m/s^2, no jerk bound)\n",
      scenario.name.c_str(), x.exit_line_s() - start_s, scenario.ego.speed_mps, t_min, lim.v_max,
      lim.a_lat_max, lim.a_min, lim.a_max);
  int code = kExitOk;
  for (const char* name : {"icmp", "pf", "gap"}) {
    sim::Scenario s = scenario;
    s.planner.name = name;
    const sim::RunLog log = sim::RunScenario(s);
    if (log.travel_time < 0.0) {
      std::printf("  %-5s did not cross (%s)\n", name, log.message.c_str());
      code = kExitRunError;
      continue;
    }
    std::printf("  %-5s %.2f s, %.3f x the least time\n", name, log.travel_time,
                log.travel_time / t_min);
  }
  return code;
}

}  // namespace

sim::Scenario LoadScenarioArgument(const std::string& argument) {
  constexpr std::string_view kPrefix = "embedded:";
  if (argument.rfind(kPrefix, 0) != 0) return sim::LoadScenarioFile(argument);
  const std::string name = argument.substr(kPrefix.size());
  for (const auto n : sim::EmbeddedScenarioNames()) {
    if (n == name) return sim::LoadEmbeddedScenario(name);
  }
  throw BadInput(argument + ": no such built-in scenario; expected one of " + EmbeddedNames());
}

void AddRunCommands(CLI::App& app, Action& action) {
  auto flags = std::make_shared<RunFlags>();
  CLI::App* run = app.add_subcommand("run", "Simulate a scenario and write its outputs");
  run->add_option(
         "scenario", flags->scenario,
         "Scenario file (YAML), or embedded:NAME for a built-in one (" + EmbeddedNames() + ")")
      ->required();
  run->add_option("--planner", flags->planner,
                  "Planner, overriding the scenario's: " + Join(sim::PlannerNames(), ", "));
  run->add_option("--planner-lib", flags->planner_lib,
                  "Planner plug-in (a shared library, docs/plugins.md) to run as the planner "
                  "plugin");
  run->add_option("--seed", flags->seed, "Seed, overriding the scenario's")
      ->check(CLI::Range(0, 2147483647));
  run->add_option("--duration", flags->duration, "Simulated seconds before a timeout")
      ->check(CLI::Range(1.0, 3600.0));
  run->add_option("--out", flags->out, "Output folder (default out/<scenario name>)");
  AddRenderFlags(*run, flags->render);
  run->callback([&action, flags] {
    action = [flags] {
      sim::Scenario scenario = LoadScenarioArgument(flags->scenario);
      ApplyOverrides(scenario, *flags);
      const std::filesystem::path out = flags->out.empty()
                                            ? std::filesystem::path("out") / scenario.name
                                            : std::filesystem::path(flags->out);
      return RunAndWrite(scenario, out, flags->render);
    };
  });

  auto validate_path = std::make_shared<std::string>();
  CLI::App* validate = app.add_subcommand("validate", "Check a scenario file and exit");
  validate->add_option("scenario", *validate_path, "Scenario file (YAML)")->required();
  validate->callback([&action, validate_path] {
    action = [validate_path] {
      const sim::Scenario s = LoadScenarioArgument(*validate_path);
      sim::MakePlanner(s.planner.name, s, sim::MakeIntersection(s));  // its options and models
      std::printf(
          "%s: valid scenario \"%s\" (seed %d, %.0f s, planner %s, %g veh/h, %zu listed "
          "vehicles)\n",
          validate_path->c_str(), s.name.c_str(), s.seed, s.duration_s, s.planner.name.c_str(),
          s.traffic.flow_rate_vph, s.traffic.vehicles.size());
      return kExitOk;
    };
  });

  auto demo_out = std::make_shared<std::string>("out/demo");
  CLI::App* demo =
      app.add_subcommand("demo", "Run the embedded default scenario (medium-flow left turn)");
  demo->add_option("--out", *demo_out, "Output folder")->capture_default_str();
  demo->callback([&action, demo_out] {
    action = [demo_out] {
      const sim::Scenario scenario = sim::LoadEmbeddedScenario("default");
      RenderFlags video;  // bird's-eye, 1280x720, 30 frames/s
      video.video = (std::filesystem::path(*demo_out) / "video.mp4").string();
      const int code = RunAndWrite(scenario, *demo_out, video);
      std::printf(
          "demo outputs: %s/summary.json, tracks.csv, ego.csv, drivers.csv, plans.jsonl, "
          "scene.json, video.mp4\n",
          demo_out->c_str());
      return code;
    };
  });

  auto free_flow_path = std::make_shared<std::string>("embedded:default");
  CLI::App* free_flow = app.add_subcommand(
      "free-flow",
      "The ego's turn on an empty road: the least time under the ICMP's speed limits, and each "
      "planner's travel time against it");
  free_flow->add_option("scenario", *free_flow_path, "Scenario file (YAML) or embedded:NAME")
      ->capture_default_str();
  free_flow->callback([&action, free_flow_path] {
    action = [free_flow_path] { return FreeFlow(LoadScenarioArgument(*free_flow_path)); };
  });

  CLI::App* reference = app.add_subcommand(
      "scenario-reference", "Print the reference of every scenario field (Markdown)");
  reference->callback([&action] {
    action = [] {
      std::fputs(sim::ScenarioReference().c_str(), stdout);
      return kExitOk;
    };
  });

  AddRenderCommands(app, action);  // render RUN_DIR (app/render_commands.cpp)
  AddStudyCommands(app, action);   // study, study merge (app/study_commands.cpp)
}

}  // namespace turnlab::app
