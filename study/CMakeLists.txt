# study/: study files, their expansion into runs, run records and the study and tracking reports.
turnlab_module(study PUBLIC_DEPS turnlab_logs turnlab_eval turnlab_sim turnlab_peer
               PRIVATE_DEPS nlohmann_json::nlohmann_json yaml-cpp)
