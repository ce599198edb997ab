#include "sim/planner_plugin.h"

#include <dlfcn.h>

#include <filesystem>
#include <optional>

#include "common/error.h"
#include "planner/plugin.h"

namespace turnlab::sim {
namespace {

struct LoadedPlugin {
  std::string path;
  const TurnlabPlannerPlugin* entry = nullptr;
};

// the process's plug-in: set once by the command line, read by every run
std::optional<LoadedPlugin>& Loaded() {
  static std::optional<LoadedPlugin> loaded;
  return loaded;
}

}  // namespace

std::string LoadPlannerPlugin(const std::string& path) {
  const auto fail = [&](const std::string& what) { throw InputError(path + ": " + what); };
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) fail("no such planner plug-in file");
  // an absolute path, so dlopen never searches the library path for a bare file name
  const std::string file = std::filesystem::absolute(path).string();
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) fail(std::string("cannot load the planner plug-in: ") + dlerror());
  using Entry = const TurnlabPlannerPlugin* (*)();
  const auto entry = reinterpret_cast<Entry>(dlsym(handle, TURNLAB_PLANNER_PLUGIN_SYMBOL));
  if (entry == nullptr) {
    dlclose(handle);
    fail("not a turnlab planner plug-in: no entry point " TURNLAB_PLANNER_PLUGIN_SYMBOL
         " (define it with TURNLAB_PLANNER_PLUGIN, planner/plugin.h)");
  }
  const TurnlabPlannerPlugin* plugin = entry();
  if (plugin == nullptr) fail(TURNLAB_PLANNER_PLUGIN_SYMBOL " returned no plug-in");
  const std::string rebuild = ": rebuild it against this turnlab's installed headers";
  if (plugin->abi != TURNLAB_PLANNER_PLUGIN_ABI) {
    fail("planner plug-in built for plug-in ABI " + std::to_string(plugin->abi) +
         ", this turnlab has ABI " + std::to_string(TURNLAB_PLANNER_PLUGIN_ABI) + rebuild);
  }
  if (plugin->layout != planner::PluginLayout()) {
    fail("planner plug-in built with headers whose types differ from this turnlab's (layout " +
         std::to_string(plugin->layout) + ", expected " + std::to_string(planner::PluginLayout()) +
         ")" + rebuild);
  }
  if (plugin->make == nullptr) fail("planner plug-in has no factory");
  Loaded() = LoadedPlugin{path, plugin};  // the handle stays open: its code runs until exit
  return plugin->name != nullptr ? plugin->name : "";
}

bool PlannerPluginLoaded() { return Loaded().has_value(); }

std::unique_ptr<planner::Planner> MakePluginPlanner(const Scenario& scenario,
                                                    const world::Intersection& intersection) {
  if (!Loaded()) {
    throw InputError(
        "planner plugin: no planner plug-in is loaded; pass --planner-lib PATH.so "
        "(docs/plugins.md)");
  }
  const planner::PluginContext context{&intersection, &scenario.ego.vehicle,
                                       scenario.simulation.planning_dt_s, scenario.seed};
  std::unique_ptr<planner::Planner> planner;
  try {
    planner = Loaded()->entry->make(context);
  } catch (const std::invalid_argument& e) {
    throw InputError(Loaded()->path + ": the planner plug-in refused the scenario: " + e.what());
  }
  if (!planner) throw InputError(Loaded()->path + ": the planner plug-in made no planner");
  return planner;
}

}  // namespace turnlab::sim
