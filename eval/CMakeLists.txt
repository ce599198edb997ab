# eval/: metrics of a run log (PET, travel time, jerk, TTC, intention prediction, timing),
# tracking error of executed against planned motion, and the study statistics.
turnlab_module(eval PUBLIC_DEPS turnlab_sim PRIVATE_DEPS nlohmann_json::nlohmann_json)
