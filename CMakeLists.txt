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
option(TURNLAB_BUILD_PYTHON "Build the Python module (pybind11, docs/python.md)" ON)

option(TURNLAB_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TURNLAB_FUZZ "Build the libFuzzer targets of fuzz/ (clang only)" OFF)

# make sanitize / make fuzz (docs/reliability.md): one clang build serves both, every library
# instrumented for the sanitizers and, with TURNLAB_FUZZ, for libFuzzer's coverage.
if(TURNLAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(TURNLAB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TURNLAB_FUZZ needs clang (libFuzzer): configure with CXX=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# One interface target carries the project's warning flags (docs/design.md, "Code conventions").
add_library(turnlab_warnings INTERFACE)
target_compile_options(turnlab_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<BOOL:${TURNLAB_WERROR}>:-Werror>)

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED CONFIG)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(pugixml REQUIRED)
find_package(CLI11 QUIET CONFIG)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(FREETYPE REQUIRED IMPORTED_TARGET freetype2)
find_package(PNG REQUIRED)
if(TURNLAB_BUILD_PYTHON)
  # Debian's interpreter, whose python3-numpy and pybind11 the module is built for
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "pybind11 not found: run scripts/install-deps.sh (Debian's pybind11-dev), "
                        "or configure with -DTURNLAB_BUILD_PYTHON=OFF to build without the Python "
                        "module")
  endif()
  # the modules link into the Python extension, a shared library; without interposition of
  # their functions the compiler inlines as it does for the executable alone
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()
# where cmake --install puts the package turnlab, under the prefix (Debian's layout:
# /usr/lib/python3/dist-packages for the .deb)
set(TURNLAB_PYTHON_PACKAGES_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages CACHE STRING
    "Python packages folder under the install prefix")

# Includes are rooted at the top of the tree: #include "planner/icmp/bezier_path.h".
set(TURNLAB_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
set(TURNLAB_ASSETS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/assets)

# turnlab_module(NAME PUBLIC_DEPS ... PRIVATE_DEPS ...) makes the library turnlab_NAME from the
# .cpp files of folder NAME. Third-party libraries that a module wraps go in PRIVATE_DEPS so their
# headers stay out of the module's public headers (docs/design.md, "Code conventions").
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
endfunction()

# Modules in dependency order: each uses only modules above it (docs/architecture.md).
# turnlab_embed_files(TARGET OUTPUT FILES...) compiles copies of asset files into TARGET: it writes
# the generated header OUTPUT (a path under generated/, included as "OUTPUT") with one line
# {"STEM", R"turnlab_embed(TEXT)turnlab_embed"}, per file, in the order given. It runs at configure
# time and configure re-runs when a file changes, so the asset file stays the one source; a binary
# copied anywhere keeps what it needs.
function(turnlab_embed_files target output)
  set(entries "")
  foreach(file ${ARGN})
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
    get_filename_component(stem ${file} NAME_WE)
    file(READ ${file} text)
    string(FIND "${text}" ")turnlab_embed\"" clash)
    if(NOT clash EQUAL -1)
      message(FATAL_ERROR "${file} contains the raw-string delimiter )turnlab_embed\"")
    endif()
    string(APPEND entries "    {\"${stem}\", R\"turnlab_embed(${text})turnlab_embed\"},\n")
  endforeach()
  file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/generated/${output}
       CONTENT "// Generated by turnlab_embed_files (CMakeLists.txt): do not edit.\n@entries@" @ONLY)
  target_include_directories(${target} PRIVATE ${CMAKE_BINARY_DIR}/generated)
endfunction()

add_subdirectory(common)
add_subdirectory(world)
add_subdirectory(vehicles)
add_subdirectory(planner)
add_subdirectory(sim)
add_subdirectory(eval)
add_subdirectory(logs)
add_subdirectory(peer)
add_subdirectory(study)
add_subdirectory(datasets)
add_subdirectory(render)
add_subdirectory(replay)
add_subdirectory(app)
if(TURNLAB_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(TURNLAB_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED CONFIG)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(TURNLAB_FUZZ)
  add_subdirectory(fuzz)
endif()

if(TURNLAB_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

include(cmake/install.cmake)  # cmake --install, the plug-in SDK, make package
