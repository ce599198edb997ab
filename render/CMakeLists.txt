# render/ draws a plain scene description (render/scene.h) and so needs only common/ (DESIGN.md
# allows world/ for geometry; not needed yet). OSMesa, FreeType and libpng stay PRIVATE.
turnlab_module(render PUBLIC_DEPS turnlab_common
               PRIVATE_DEPS PkgConfig::OSMESA PkgConfig::FREETYPE PNG::PNG)
