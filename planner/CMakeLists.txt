turnlab_module(planner PUBLIC_DEPS turnlab_common turnlab_world turnlab_vehicles
               PRIVATE_DEPS NLopt::nlopt yaml-cpp)
