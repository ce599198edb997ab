turnlab_module(sim PUBLIC_DEPS turnlab_planner turnlab_planner_icmp turnlab_planner_baselines)

# Scenario files: yaml-cpp stays inside sim/scenario_loader.cpp.
target_link_libraries(turnlab_sim PRIVATE yaml-cpp)
# Planner plug-ins: dlopen stays inside sim/planner_plugin.cpp.
target_link_libraries(turnlab_sim PRIVATE ${CMAKE_DL_LIBS})

# Embedded copies of assets/scenarios/*.yaml (sim/embedded_scenarios.h).
file(GLOB turnlab_scenario_files CONFIGURE_DEPENDS ${TURNLAB_ASSETS_DIR}/scenarios/*.yaml)
list(SORT turnlab_scenario_files)
turnlab_embed_files(turnlab_sim sim/embedded_scenarios_data.inc ${turnlab_scenario_files})
