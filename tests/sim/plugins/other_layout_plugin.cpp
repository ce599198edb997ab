// A plug-in built with headers whose types have other sizes: its layout fingerprint differs
// (tests/sim/planner_plugin_test.cpp).
#include "planner/plugin.h"

extern "C" __attribute__((visibility("default"))) const TurnlabPlannerPlugin*
turnlab_planner_plugin() {
  static const TurnlabPlannerPlugin plugin{
      TURNLAB_PLANNER_PLUGIN_ABI, turnlab::planner::PluginLayout() + 1, "other_layout", nullptr};
  return &plugin;
}
