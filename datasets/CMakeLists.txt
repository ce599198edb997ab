# datasets/: naturalistic interaction data (synthesised with a human-driver planner) that the
# ICMP's conflict-point models are fitted on.
turnlab_module(datasets PUBLIC_DEPS turnlab_sim turnlab_planner_icmp PRIVATE_DEPS pugixml::pugixml)
