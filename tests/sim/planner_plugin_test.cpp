// Planner plug-ins (sim/planner_plugin.h): the example plug-in drives runs as the planner
// "plugin"; a missing file, a library without the entry point, another ABI, other headers and a
// refusing factory are input errors naming the library and what is wrong.
#include "sim/planner_plugin.h"

#include <gtest/gtest.h>

#include <string>

#include "common/error.h"
#include "sim/embedded_scenarios.h"
#include "sim/simulation.h"

namespace turnlab::sim {
namespace {

std::string Plugin(const std::string& name) {
  return std::string(TURNLAB_TEST_PLUGINS) + "/" + name + ".so";
}

// The message of the InputError `f` throws ("" when it throws none).
template <class F>
std::string InputErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(PlannerPlugin, NoPluginLoadedIsInputErrorNamingTheFlag) {
  EXPECT_FALSE(PlannerPluginLoaded());
  const Scenario s = LoadEmbeddedScenario("default");
  const std::string e = InputErrorOf([&] { MakePlanner("plugin", s, MakeIntersection(s)); });
  EXPECT_TRUE(Contains(e, "--planner-lib")) << e;
}

TEST(PlannerPlugin, ExamplePluginDrivesTheDefaultScenarioThroughTheTurn) {
  EXPECT_EQ(LoadPlannerPlugin(Plugin("window_planner")), "window");
  EXPECT_TRUE(PlannerPluginLoaded());
  Scenario s = LoadEmbeddedScenario("default");
  s.planner.name = "plugin";
  const RunLog log = RunScenario(s);
  EXPECT_EQ(log.planner, "window");
  EXPECT_EQ(log.status, RunStatus::kCompleted) << log.message;
  EXPECT_GT(log.travel_time, 0.0);
  EXPECT_FALSE(log.plans.empty());
}

TEST(PlannerPlugin, BadLibrariesAreInputErrorsNamingTheFileAndTheFault) {
  const struct {
    std::string file, fault;
  } cases[] = {
      {Plugin("missing"), "no such planner plug-in file"},
      {std::string(TURNLAB_SOURCE_DIR) + "/README.md", "cannot load the planner plug-in"},
      {Plugin("no_entry_plugin"), "no entry point turnlab_planner_plugin"},
      {Plugin("other_abi_plugin"), "built for plug-in ABI 2, this turnlab has ABI 1"},
      {Plugin("other_layout_plugin"), "types differ from this turnlab's"},
  };
  for (const auto& c : cases) {
    const std::string e = InputErrorOf([&] { LoadPlannerPlugin(c.file); });
    EXPECT_TRUE(Contains(e, c.file + ": ")) << e;
    EXPECT_TRUE(Contains(e, c.fault)) << e;
  }
}

TEST(PlannerPlugin, RefusingFactoryIsInputErrorWithItsMessage) {
  LoadPlannerPlugin(Plugin("refusing_plugin"));
  const Scenario s = LoadEmbeddedScenario("default");
  const std::string e = InputErrorOf([&] { MakePlanner("plugin", s, MakeIntersection(s)); });
  EXPECT_TRUE(Contains(e, "refused the scenario: needs a seed other than 1")) << e;
}

}  // namespace
}  // namespace turnlab::sim
