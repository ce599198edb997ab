# An out-of-tree turnlab planner plug-in (docs/plugins.md). Build it against an installed turnlab:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/turnlab/is/installed && cmake --build build
# and run it: turnlab run embedded:default --planner-lib build/libwindow_planner.so
cmake_minimum_required(VERSION 3.25)
project(window_planner LANGUAGES CXX)

find_package(turnlab 0.1 REQUIRED)

add_library(window_planner MODULE window_planner.cpp)
target_link_libraries(window_planner PRIVATE turnlab::planner)
# only the entry point is exported
set_target_properties(window_planner PROPERTIES CXX_VISIBILITY_PRESET hidden PREFIX lib)
