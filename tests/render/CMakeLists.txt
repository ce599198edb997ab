# One test executable per *_test.cpp file in this folder.
file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${tests})
  get_filename_component(name ${src} NAME_WE)
  turnlab_add_test(render_${name} SOURCES ${src} LIBS turnlab_render)
endforeach()
