# What `cmake --install` and `make package` deliver (docs/plugins.md): the turnlab binary, the
# example scenarios, studies and models, and the planner plug-in SDK: the headers a plug-in
# sees (planner/plugin.h and what it includes, nothing more) and one static library with the
# code they declare, exported as the CMake package turnlab (target turnlab::planner) and as
# the pkg-config module turnlab.
include(CMakePackageConfigHelpers)

set(TURNLAB_SDK_HEADERS
    common/angles.h common/error.h common/fields.h common/format.h common/path.h common/pose.h
    common/trajectory.h common/vec2.h common/vehicle_state.h planner/planner.h planner/plugin.h
    planner/rejection.h vehicles/vehicle_params.h world/intersection.h)
set(TURNLAB_SDK_SOURCES
    common/format.cpp common/path.cpp common/trajectory.cpp planner/planner.cpp planner/rejection.cpp
    vehicles/vehicle_params.cpp world/intersection.cpp)
list(TRANSFORM TURNLAB_SDK_SOURCES PREPEND ${TURNLAB_ROOT}/)

# compiled apart from the modules: a plug-in is a shared library, so this code is position
# independent
add_library(turnlab_planner_sdk STATIC ${TURNLAB_SDK_SOURCES})
set_target_properties(turnlab_planner_sdk PROPERTIES POSITION_INDEPENDENT_CODE ON
                      OUTPUT_NAME turnlab_planner EXPORT_NAME planner)
target_include_directories(turnlab_planner_sdk PUBLIC
  $<BUILD_INTERFACE:${TURNLAB_ROOT}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/turnlab>)
target_compile_features(turnlab_planner_sdk PUBLIC cxx_std_20)
target_link_libraries(turnlab_planner_sdk PRIVATE $<BUILD_INTERFACE:turnlab_warnings>)
add_library(turnlab::planner ALIAS turnlab_planner_sdk)

set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/turnlab)
install(TARGETS turnlab EXPORT turnlabTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS turnlab_planner_sdk EXPORT turnlabTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(header ${TURNLAB_SDK_HEADERS})
  get_filename_component(dir ${header} DIRECTORY)
  install(FILES ${TURNLAB_ROOT}/${header}
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/turnlab/${dir})
endforeach()
install(EXPORT turnlabTargets NAMESPACE turnlab:: DESTINATION ${config_dir})
configure_package_config_file(${TURNLAB_ROOT}/cmake/turnlabConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/turnlabConfig.cmake INSTALL_DESTINATION ${config_dir})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/turnlabConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/turnlabConfig.cmake ${CMAKE_BINARY_DIR}/turnlabConfigVersion.cmake
        DESTINATION ${config_dir})
# the prefix relative to the .pc file, so any --prefix and the .deb's /usr hold
file(RELATIVE_PATH TURNLAB_PC_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
configure_file(${TURNLAB_ROOT}/cmake/turnlab.pc.in ${CMAKE_BINARY_DIR}/turnlab.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/turnlab.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# the files a user starts from (the binary carries its own copies of scenarios and models)
install(DIRECTORY ${TURNLAB_ASSETS_DIR}/scenarios ${TURNLAB_ASSETS_DIR}/studies
                  ${TURNLAB_ASSETS_DIR}/models
        DESTINATION ${CMAKE_INSTALL_DATADIR}/turnlab)
install(DIRECTORY ${TURNLAB_ROOT}/examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/turnlab/examples)
install(FILES ${TURNLAB_ROOT}/README.md ${TURNLAB_ROOT}/docs/plugins.md
              ${TURNLAB_ROOT}/docs/python.md ${TURNLAB_ROOT}/docs/cluster.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})

# make package: a .deb of the same files, for /usr
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME turnlab)
set(CPACK_PACKAGE_VENDOR turnlab)
set(CPACK_PACKAGE_CONTACT "turnlab maintainers <turnlab@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Physics-backed testbed for left-turn motion planners at intersections")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # the shared libraries' packages, from dpkg-shlibdeps
set(CPACK_DEBIAN_PACKAGE_DEPENDS "fonts-dejavu-core, libosmesa6, ffmpeg")  # loaded or run
if(TURNLAB_BUILD_PYTHON)  # the module is built for one interpreter version
  math(EXPR next_minor "${Python_VERSION_MINOR} + 1")
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS
         ", python3 (>= ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}~)"
         ", python3 (<< ${Python_VERSION_MAJOR}.${next_minor}), python3-numpy")
  set(CPACK_DEBIAN_PACKAGE_SUGGESTS "python3-distributed, python3-matplotlib")  # Dask, figures
endif()
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "sumo")  # turnlab peer sumo (docs/sumo.md)
include(CPack)
