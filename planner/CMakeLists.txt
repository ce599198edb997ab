# planner/: the Planner interface and what every planner shares (prediction, TTC, drivability,
# cooperation criteria, speed limits, fastest profile along a path). The ICMP and the baselines
# are libraries of their own below it; neither sees the other.
turnlab_module(planner PUBLIC_DEPS turnlab_common turnlab_world turnlab_vehicles)
add_subdirectory(icmp)
add_subdirectory(baselines)
