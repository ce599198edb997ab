#include "sim/planner_registry.h"

#include <filesystem>

#include "common/error.h"
#include "planner/baselines/gap_acceptance.h"
#include "planner/baselines/potential_field.h"
#include "sim/planner_plugin.h"

namespace turnlab::sim {
namespace {

std::unique_ptr<planner::Planner> MakeIcmp(const Scenario& s, const world::Intersection& ix) {
  return std::make_unique<planner::IcmpPlanner>(ix, s.ego.vehicle, s.ego.controller, s.planner.icmp,
                                                IcmpConflictModels(s));
}

std::unique_ptr<planner::Planner> MakePotentialField(const Scenario& s,
                                                     const world::Intersection& ix) {
  return std::make_unique<planner::PotentialFieldPlanner>(ix, s.ego.vehicle, s.planner.pf);
}

std::unique_ptr<planner::Planner> MakeGapAcceptance(const Scenario& s,
                                                    const world::Intersection& ix) {
  return std::make_unique<planner::GapAcceptancePlanner>(ix, s.planner.gap);
}

// the names must match the choices of PlannerSpec::name (sim/scenario.h), which a test checks
constexpr PlannerEntry kPlanners[] = {
    {"icmp", "the intended cooperative motion planner (paper §3)", MakeIcmp},
    {"pf", "the predictive potential-field baseline", MakePotentialField},
    {"gap", "the gap-acceptance baseline (critical gap)", MakeGapAcceptance},
    {"plugin", "the planner of the plug-in --planner-lib loads (docs/plugins.md)",
     MakePluginPlanner},
};

}  // namespace

std::span<const PlannerEntry> Planners() { return kPlanners; }

std::vector<std::string> PlannerNames() {
  std::vector<std::string> names;
  for (const auto& p : kPlanners) names.emplace_back(p.name);
  return names;
}

std::unique_ptr<planner::Planner> MakePlanner(std::string_view name, const Scenario& scenario,
                                              const world::Intersection& intersection) {
  for (const auto& p : kPlanners) {
    if (p.name == name) return p.make(scenario, intersection);
  }
  std::string known;
  for (const auto& p : kPlanners) known += (known.empty() ? "" : ", ") + std::string(p.name);
  throw InputError("unknown planner \"" + std::string(name) + "\": expected one of " + known);
}

planner::ConflictModels IcmpConflictModels(const Scenario& scenario) {
  const planner::IcmpOptions& o = scenario.planner.icmp;
  if (o.conflict_model != planner::ConflictModel::kGmm) return {};
  if (o.models.empty()) return planner::DefaultConflictModels();
  std::filesystem::path dir = o.models;
  // relative to the scenario file, unless the scenario is built in ("<embedded>/...")
  if (dir.is_relative() && !scenario.source.empty() && scenario.source.front() != '<') {
    dir = std::filesystem::path(scenario.source).parent_path() / dir;
  }
  try {
    return planner::LoadConflictModels(dir);
  } catch (const InputError& e) {
    throw InputError("planner.icmp.models: " + std::string(e.what()));
  }
}

}  // namespace turnlab::sim
