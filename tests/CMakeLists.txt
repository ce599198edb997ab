# turnlab_add_test(NAME SOURCES... LIBS...) builds one GoogleTest executable and registers its
# tests with CTest. Tests run from the source root so they can read assets/ and golden files.
function(turnlab_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main turnlab_warnings)
  target_compile_definitions(${name} PRIVATE TURNLAB_SOURCE_DIR="${TURNLAB_ROOT}"
                                             TURNLAB_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} WORKING_DIRECTORY ${TURNLAB_ROOT} DISCOVERY_TIMEOUT 60)
endfunction()

# turnlab_folder_tests(DIR LIBS...): one test executable per DIR/*_test.cpp, named after the
# folder and the file (planner/icmp/gmm_test.cpp -> planner_icmp_gmm_test). Tests mirror the
# source folders and link only the module they test (and what it uses).
function(turnlab_folder_tests dir)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
  string(REPLACE "/" "_" prefix ${dir})
  foreach(src ${tests})
    get_filename_component(name ${src} NAME_WE)
    turnlab_add_test(${prefix}_${name} SOURCES ${src} LIBS ${ARG_LIBS})
  endforeach()
endfunction()

turnlab_folder_tests(common LIBS turnlab_common)
turnlab_folder_tests(world LIBS turnlab_world)
turnlab_folder_tests(vehicles LIBS turnlab_vehicles)
turnlab_folder_tests(planner LIBS turnlab_planner turnlab_planner_icmp)
turnlab_folder_tests(planner/icmp LIBS turnlab_planner_icmp)
turnlab_folder_tests(planner/baselines LIBS turnlab_planner_baselines)
turnlab_folder_tests(sim LIBS turnlab_sim turnlab_logs)  # the run loop and what it writes
# planner plug-ins (sim/planner_plugin.h), built against the plug-in SDK as a user builds one:
# the example plug-in and four that must be refused
set(turnlab_test_plugins window_planner ${TURNLAB_ROOT}/examples/planner_plugin/window_planner.cpp)
foreach(name other_abi other_layout no_entry refusing)
  list(APPEND turnlab_test_plugins ${name}_plugin ${CMAKE_CURRENT_SOURCE_DIR}/sim/plugins/${name}_plugin.cpp)
endforeach()
set(turnlab_test_plugin_files "")
while(turnlab_test_plugins)
  list(POP_FRONT turnlab_test_plugins name src)
  add_library(test_${name} MODULE ${src})
  target_link_libraries(test_${name} PRIVATE turnlab::planner)
  set_target_properties(test_${name} PROPERTIES CXX_VISIBILITY_PRESET hidden PREFIX ""
                        OUTPUT_NAME ${name} LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins)
  add_dependencies(sim_planner_plugin_test test_${name})
endwhile()
target_compile_definitions(sim_planner_plugin_test
                           PRIVATE TURNLAB_TEST_PLUGINS="${CMAKE_BINARY_DIR}/plugins")
turnlab_folder_tests(eval LIBS turnlab_eval turnlab_logs)  # metrics as summary.json holds them
turnlab_folder_tests(logs LIBS turnlab_logs)
turnlab_folder_tests(peer LIBS turnlab_peer turnlab_logs pugixml::pugixml)
turnlab_folder_tests(study LIBS turnlab_study)
turnlab_folder_tests(datasets LIBS turnlab_datasets turnlab_logs)  # run_tracks: tracks.csv read back
turnlab_folder_tests(render LIBS turnlab_render)
turnlab_folder_tests(replay LIBS turnlab_replay)
add_subdirectory(app)

# scripts/study_figures.py on a small generated study folder; Debian's python3-matplotlib lives
# with /usr/bin/python3, which is preferred over other interpreters on the PATH.
find_program(TURNLAB_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(TURNLAB_PYTHON3 python3)
if(TURNLAB_PYTHON3)
  add_test(NAME scripts_study_figures
           COMMAND ${TURNLAB_PYTHON3} ${TURNLAB_ROOT}/tests/scripts/study_figures_test.py
           WORKING_DIRECTORY ${TURNLAB_ROOT})
  add_test(NAME scripts_yield_curve_figure
           COMMAND ${TURNLAB_PYTHON3} ${TURNLAB_ROOT}/tests/scripts/yield_curve_figure_test.py
           WORKING_DIRECTORY ${TURNLAB_ROOT})
  add_test(NAME scripts_real_data
           COMMAND ${TURNLAB_PYTHON3} ${TURNLAB_ROOT}/tests/scripts/real_data_scripts_test.py
           WORKING_DIRECTORY ${TURNLAB_ROOT})
endif()

# scripts/run-benchmarks.sh (make bench) on stand-in benchmark programs.
add_test(NAME scripts_run_benchmarks COMMAND bash ${TURNLAB_ROOT}/tests/scripts/run_benchmarks_test.sh)

# cmake --install and the plug-in SDK from the prefix alone (docs/plugins.md)
add_test(NAME scripts_install COMMAND bash ${TURNLAB_ROOT}/tests/scripts/install_test.sh
                                      ${TURNLAB_ROOT} ${CMAKE_BINARY_DIR})

# the Python module from the build tree, on the interpreter it was built for (docs/python.md)
if(TURNLAB_BUILD_PYTHON)
  add_test(NAME python_turnlab
           COMMAND ${Python_EXECUTABLE} ${TURNLAB_ROOT}/tests/python/turnlab_test.py
                   $<TARGET_FILE:turnlab> ${CMAKE_BINARY_DIR}/plugins)
  # a real Dask scheduler and two workers on 127.0.0.1 (docs/cluster.md)
  add_test(NAME python_dask_study
           COMMAND ${Python_EXECUTABLE} ${TURNLAB_ROOT}/tests/python/dask_study_test.py
                   $<TARGET_FILE:turnlab>)
  set_tests_properties(python_turnlab python_dask_study PROPERTIES
                       ENVIRONMENT PYTHONPATH=${CMAKE_BINARY_DIR}/python TIMEOUT 600)
endif()
