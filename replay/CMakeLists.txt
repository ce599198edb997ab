# replay/: a run log (in memory or read back from a run folder) as the renderer's frame scenes.
turnlab_module(replay PUBLIC_DEPS turnlab_logs turnlab_render turnlab_world
               PRIVATE_DEPS nlohmann_json::nlohmann_json)
