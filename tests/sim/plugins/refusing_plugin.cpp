// A plug-in whose factory refuses every scenario with std::invalid_argument
// (tests/sim/planner_plugin_test.cpp).
#include <stdexcept>

#include "planner/plugin.h"

namespace {
std::unique_ptr<turnlab::planner::Planner> Refuse(const turnlab::planner::PluginContext& c) {
  throw std::invalid_argument("needs a seed other than " + std::to_string(c.seed));
}
}  // namespace

TURNLAB_PLANNER_PLUGIN("refusing", Refuse)
