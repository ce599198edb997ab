turnlab_module(world PUBLIC_DEPS turnlab_common PRIVATE_DEPS yaml-cpp)
