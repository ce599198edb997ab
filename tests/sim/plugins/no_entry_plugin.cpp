// A shared library that is no planner plug-in: it lacks the entry point
// (tests/sim/planner_plugin_test.cpp).
extern "C" __attribute__((visibility("default"))) int some_other_function() { return 1; }
