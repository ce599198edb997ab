# The Python module turnlab (docs/python.md): the package python/turnlab/ and its C++ core
# _turnlab (pybind11), assembled in <build>/python/turnlab/ so that PYTHONPATH=<build>/python
# imports it from the build tree, and installed for the interpreter it was built for.
pybind11_add_module(_turnlab MODULE module.cpp)
target_link_libraries(_turnlab PRIVATE turnlab_study turnlab_logs yaml-cpp turnlab_warnings)
target_compile_definitions(_turnlab PRIVATE TURNLAB_BUILD_BINARY="$<TARGET_FILE:turnlab>")
set(package_dir ${CMAKE_BINARY_DIR}/python/turnlab)
set_target_properties(_turnlab PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})

file(GLOB package_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/turnlab/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/turnlab/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/turnlab/py.typed)
set(copies "")
foreach(file ${package_files})
  get_filename_component(name ${file} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name} COMMAND ${CMAKE_COMMAND} -E copy ${file}
                     ${package_dir}/${name} DEPENDS ${file})
  list(APPEND copies ${package_dir}/${name})
endforeach()
add_custom_target(turnlab_python ALL DEPENDS ${copies} _turnlab turnlab)

install(TARGETS _turnlab LIBRARY DESTINATION ${TURNLAB_PYTHON_PACKAGES_DIR}/turnlab)
install(FILES ${package_files} DESTINATION ${TURNLAB_PYTHON_PACKAGES_DIR}/turnlab)
