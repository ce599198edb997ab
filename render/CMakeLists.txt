turnlab_module(render PUBLIC_DEPS turnlab_common turnlab_world
               PRIVATE_DEPS PkgConfig::OSMESA PkgConfig::FREETYPE PNG::PNG)
