// The planner registry (sim/planner_registry.h): the names a scenario may give and the planners
// they make.
#include "sim/planner_registry.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/error.h"
#include "sim/embedded_scenarios.h"
#include "sim/simulation.h"

namespace turnlab::sim {
namespace {

// The names planner.name accepts in scenario files (its VisitFields choices).
struct NameChoices {
  std::vector<std::string> names;
  void operator()(const FieldInfo& f, std::string&) {
    if (f.name == "name") {
      for (const auto c : f.choices) names.emplace_back(c);
    }
  }
  template <class T>
  void operator()(const FieldInfo&, T&) {}
  template <class S>
  void Section(std::string_view, std::string_view, S&) {}
};

TEST(PlannerRegistry, ScenarioChoicesAreTheRegisteredPlanners) {
  PlannerSpec spec;
  NameChoices choices;
  spec.VisitFields(choices);
  EXPECT_EQ(choices.names, PlannerNames());
  EXPECT_EQ(PlannerNames(), (std::vector<std::string>{"icmp", "pf", "gap", "plugin"}));
}

TEST(PlannerRegistry, EveryEntryMakesAPlannerForTheDefaultScenario) {
  const Scenario s = LoadEmbeddedScenario("default");
  const world::Intersection ix = MakeIntersection(s);
  for (const auto& entry : Planners()) {
    if (entry.name == "plugin") continue;  // needs a loaded plug-in (planner_plugin_test.cpp)
    EXPECT_NE(MakePlanner(entry.name, s, ix), nullptr) << entry.name;
    EXPECT_FALSE(entry.doc.empty()) << entry.name;
  }
}

TEST(PlannerRegistry, UnknownNameIsBadInputListingTheKnownOnes) {
  const Scenario s = LoadEmbeddedScenario("default");
  try {
    MakePlanner("rrt", s, MakeIntersection(s));
    FAIL() << "no error for an unknown planner";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("\"rrt\": expected one of icmp, pf, gap"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace turnlab::sim
