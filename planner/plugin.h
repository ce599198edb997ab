// The one entry point of a planner plug-in (docs/plugins.md): a shared library built out of tree
// against the installed headers exports
//
//   extern "C" const TurnlabPlannerPlugin* turnlab_planner_plugin(void);
//
// through TURNLAB_PLANNER_PLUGIN(name, factory), and `turnlab run|study --planner-lib PATH.so`
// runs its planner as the planner "plugin". turnlab checks the plug-in's ABI version and the
// layout of the types it shares with it before it calls anything else, so a plug-in built
// against other headers is refused with a message instead of crashing.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "planner/planner.h"
#include "vehicles/vehicle_params.h"
#include "world/intersection.h"

/// Raised whenever a type of the plug-in interface changes incompatibly.
#define TURNLAB_PLANNER_PLUGIN_ABI 1

namespace turnlab::planner {

/// What turnlab hands a plug-in's factory for each run: constant for the run's duration.
struct PluginContext {
  const world::Intersection* intersection = nullptr;  // the run's intersection and left-turn path
  const vehicles::VehicleParams* vehicle = nullptr;   // the ego car
  double planning_dt_s = 0.1;                         // [s] period of Planner::Plan calls
  int seed = 0;                                       // the scenario's seed
};

/// A fingerprint of the sizes of every type a plug-in and turnlab exchange (and of the standard
/// library's string and vector, which differ between library ABIs). Equal on both sides is
/// required besides an equal TURNLAB_PLANNER_PLUGIN_ABI.
constexpr std::uint64_t PluginLayout() {
  const std::uint64_t sizes[] = {sizeof(PluginContext),
                                 sizeof(PlanningSnapshot),
                                 sizeof(OncomingObservation),
                                 sizeof(PlanResult),
                                 sizeof(CandidateRecord),
                                 sizeof(StepTime),
                                 sizeof(Rejection),
                                 sizeof(Trajectory),
                                 sizeof(TrajectoryPoint),
                                 sizeof(Path),
                                 sizeof(PathPoint),
                                 sizeof(VehicleState),
                                 sizeof(vehicles::VehicleParams),
                                 sizeof(world::IntersectionParams),
                                 sizeof(world::OncomingLane),
                                 sizeof(world::Intersection),
                                 sizeof(std::string),
                                 sizeof(std::vector<int>),
                                 sizeof(std::unique_ptr<Planner>)};
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a over the sizes
  for (const std::uint64_t s : sizes) h = (h ^ s) * 1099511628211ull;
  return h;
}

/// Makes the plug-in's planner for one run; throws InputError (common/error.h) or
/// std::invalid_argument for a context it cannot plan in (turnlab exits with status 2).
using PluginFactory = std::unique_ptr<Planner> (*)(const PluginContext& context);

}  // namespace turnlab::planner

/// What the entry point returns. `abi` stays the first member in every version, so turnlab can
/// read it from any plug-in.
struct TurnlabPlannerPlugin {
  int abi = 0;               // TURNLAB_PLANNER_PLUGIN_ABI of the plug-in's headers
  std::uint64_t layout = 0;  // turnlab::planner::PluginLayout() of the plug-in's headers
  const char* name = "";     // shown in messages; Planner::name() names the runs
  turnlab::planner::PluginFactory make = nullptr;
};

/// Name of the entry point turnlab looks up in a plug-in.
#define TURNLAB_PLANNER_PLUGIN_SYMBOL "turnlab_planner_plugin"

/// Defines the entry point of a plug-in whose planner `factory` makes (a PluginFactory).
#define TURNLAB_PLANNER_PLUGIN(plugin_name, factory)                                           \
  extern "C" __attribute__((visibility("default"))) const TurnlabPlannerPlugin*                \
  turnlab_planner_plugin() {                                                                   \
    static const TurnlabPlannerPlugin plugin{                                                  \
        TURNLAB_PLANNER_PLUGIN_ABI, ::turnlab::planner::PluginLayout(), plugin_name, factory}; \
    return &plugin;                                                                            \
  }
