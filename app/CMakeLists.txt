file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(app_sources)
  add_executable(turnlab ${app_sources})
  target_link_libraries(turnlab PRIVATE turnlab_study turnlab_datasets turnlab_replay turnlab_peer
                        turnlab_warnings)
  if(TARGET CLI11::CLI11)
    target_link_libraries(turnlab PRIVATE CLI11::CLI11)
  endif()
  # study --dask runs python/turnlab/study.py: installed beside the binary, or this build's
  target_compile_definitions(turnlab PRIVATE
    TURNLAB_PYTHON_INSTALL_DIR="../${TURNLAB_PYTHON_PACKAGES_DIR}"
    TURNLAB_PYTHON_BUILD_DIR="${CMAKE_BINARY_DIR}/python")
  # The figures scripts the study commands run (python3 -c TEXT), compiled in.
  turnlab_embed_files(turnlab app/embedded_scripts_data.inc ${TURNLAB_ROOT}/scripts/study_figures.py
                      ${TURNLAB_ROOT}/scripts/track_figures.py)
endif()
