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

foreach(dir common world vehicles planner sim render app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# scripts/study_figures.py on a small generated study folder; Debian's python3-matplotlib lives
# with /usr/bin/python3, which is preferred over other interpreters on the PATH.
find_program(TURNLAB_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(TURNLAB_PYTHON3 python3)
if(TURNLAB_PYTHON3)
  add_test(NAME scripts_study_figures
           COMMAND ${TURNLAB_PYTHON3} ${TURNLAB_ROOT}/tests/scripts/study_figures_test.py
           WORKING_DIRECTORY ${TURNLAB_ROOT})
endif()
