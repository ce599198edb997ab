// A plug-in whose entry point claims another plug-in ABI (tests/sim/planner_plugin_test.cpp).
#include "planner/plugin.h"

extern "C" __attribute__((visibility("default"))) const TurnlabPlannerPlugin*
turnlab_planner_plugin() {
  static const TurnlabPlannerPlugin plugin{TURNLAB_PLANNER_PLUGIN_ABI + 1,
                                           turnlab::planner::PluginLayout(), "other_abi", nullptr};
  return &plugin;
}
