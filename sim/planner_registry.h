// The planners a scenario can name (planner.name, --planner): one table of name, description and
// factory, the one place that turns a planner's name into a planner.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "planner/icmp/icmp_planner.h"
#include "planner/planner.h"
#include "sim/scenario.h"
#include "world/intersection.h"

namespace turnlab::sim {

/// One planner of the registry.
struct PlannerEntry {
  std::string_view name;  // as in scenario files and --planner
  std::string_view doc;   // one line for help texts
  /// The planner configured from the scenario's options; throws InputError for options or
  /// resources (a user's conflict-point models) that cannot be used.
  std::unique_ptr<planner::Planner> (*make)(const Scenario& scenario,
                                            const world::Intersection& intersection);
};

/// Every planner, in the order help texts list them (icmp, pf, gap, plugin).
std::span<const PlannerEntry> Planners();

/// Names of the planners, in registry order.
std::vector<std::string> PlannerNames();

/// The planner `name` configured from the scenario's options. Throws InputError naming the
/// planner, the known names and the closest one for an unknown name, or from the entry's factory.
std::unique_ptr<planner::Planner> MakePlanner(std::string_view name, const Scenario& scenario,
                                              const world::Intersection& intersection);

/// The conflict-point models of the scenario's ICMP: none for conflict_model nominal, the
/// shipped ones when planner.icmp.models is empty, else that folder's (relative to the scenario
/// file). Throws InputError "planner.icmp.models: FILE:LINE: field: what" for a missing or
/// malformed model.
planner::ConflictModels IcmpConflictModels(const Scenario& scenario);

}  // namespace turnlab::sim
