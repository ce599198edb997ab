turnlab_module(vehicles PUBLIC_DEPS turnlab_common turnlab_world PRIVATE_DEPS PkgConfig::BULLET)
