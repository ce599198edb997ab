# One benchmark executable per *_bench.cpp file.
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${benches})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE turnlab_study turnlab_replay benchmark::benchmark
                        turnlab_warnings)
  target_compile_definitions(${name} PRIVATE TURNLAB_SOURCE_DIR="${TURNLAB_ROOT}")
endforeach()
