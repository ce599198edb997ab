cmake_minimum_required(VERSION 3.25)
project(turnlab VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TURNLAB_BUILD_TESTS "Build the GoogleTest suites" ON)
option(TURNLAB_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(TURNLAB_WERROR "Treat compiler warnings as errors" OFF)

# One interface target carries the project's warning flags (STYLE.md, "Build and format").
add_library(turnlab_warnings INTERFACE)
target_compile_options(turnlab_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<BOOL:${TURNLAB_WERROR}>:-Werror>)

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED CONFIG)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 QUIET CONFIG)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
find_package(PNG REQUIRED)

# Includes are rooted at the top of the tree: #include "planner/bezier_path.h".
set(TURNLAB_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
set(TURNLAB_ASSETS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/assets)

# turnlab_module(NAME PUBLIC_DEPS ... PRIVATE_DEPS ...) makes the library turnlab_NAME from the
# .cpp files of folder NAME. Third-party libraries that a module wraps go in PRIVATE_DEPS so their
# headers stay out of the module's public headers (STYLE.md).
function(turnlab_module name)
  cmake_parse_arguments(ARG "" "" "PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  if(NOT sources)  # a module still being written: headers only
    add_library(turnlab_${name} INTERFACE)
    target_include_directories(turnlab_${name} INTERFACE ${TURNLAB_ROOT})
    target_link_libraries(turnlab_${name} INTERFACE ${ARG_PUBLIC_DEPS})
    return()
  endif()
  add_library(turnlab_${name} STATIC ${sources})
  target_include_directories(turnlab_${name} PUBLIC ${TURNLAB_ROOT})
  target_link_libraries(turnlab_${name} PUBLIC ${ARG_PUBLIC_DEPS}
                        PRIVATE ${ARG_PRIVATE_DEPS} turnlab_warnings)
  target_compile_definitions(turnlab_${name} PRIVATE TURNLAB_ASSETS_DIR="${TURNLAB_ASSETS_DIR}")
endfunction()

add_subdirectory(common)
add_subdirectory(world)
add_subdirectory(vehicles)
add_subdirectory(planner)
add_subdirectory(sim)
add_subdirectory(render)
add_subdirectory(app)

if(TURNLAB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED CONFIG)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(TURNLAB_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
