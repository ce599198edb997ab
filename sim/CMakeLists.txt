turnlab_module(sim PUBLIC_DEPS turnlab_common turnlab_world turnlab_vehicles turnlab_planner
               PRIVATE_DEPS nlohmann_json::nlohmann_json)
