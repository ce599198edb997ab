# logs/: what a run writes (the run folder) and the one reader of a run folder.
turnlab_module(logs PUBLIC_DEPS turnlab_eval turnlab_sim PRIVATE_DEPS nlohmann_json::nlohmann_json)
