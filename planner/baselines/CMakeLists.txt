# The baselines beside the ICMP: gap acceptance and the predictive potential field.
turnlab_module(planner_baselines PUBLIC_DEPS turnlab_planner)
