// Planner plug-ins (planner/plugin.h, docs/plugins.md): the one place that loads a user's shared
// library and checks it. A loaded plug-in is the registry's planner "plugin" for the rest of the
// process (and of the study's run processes, which inherit it); it is never unloaded.
#pragma once

#include <memory>
#include <string>

#include "planner/planner.h"
#include "sim/scenario.h"
#include "world/intersection.h"

namespace turnlab::sim {

/// Loads the plug-in at `path` and makes it the planner "plugin"; returns its name. Throws
/// InputError "PATH: what" for a missing file, a library that does not load, one without the
/// entry point, or one built for another plug-in ABI or with other headers. Loading a second
/// plug-in replaces the first as the planner "plugin".
std::string LoadPlannerPlugin(const std::string& path);

/// Whether a plug-in is loaded.
bool PlannerPluginLoaded();

/// The plug-in's planner for a run of `scenario`. Throws InputError when no plug-in is loaded
/// or the plug-in refuses the run (its factory threw std::invalid_argument or returned none).
std::unique_ptr<planner::Planner> MakePluginPlanner(const Scenario& scenario,
                                                    const world::Intersection& intersection);

}  // namespace turnlab::sim
