# render/ draws a plain scene description (render/scene.h) and so needs only common/; it knows
# nothing of planners or run logs (replay/ builds its scenes). FreeType and libpng stay PRIVATE;
# libOSMesa is not linked but loaded on first use (render/osmesa_context.cpp), so commands that do
# not render never load it and LLVM. Only its headers are needed to build.
turnlab_module(render PUBLIC_DEPS turnlab_common
               PRIVATE_DEPS PkgConfig::FREETYPE PNG::PNG ${CMAKE_DL_LIBS})
target_include_directories(turnlab_render PRIVATE ${OSMESA_INCLUDE_DIRS})
