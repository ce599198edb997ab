# peer/: SUMO as a peer of the planners: the scenario exported as a SUMO network and routes,
# Debian's sumo run on it, and its trajectories read back as a run log (docs/sumo.md).
turnlab_module(peer PUBLIC_DEPS turnlab_sim PRIVATE_DEPS pugixml::pugixml)
