# Soak finding (assets/studies/soak.yaml, run equal_lanes-2170-icmp, build edfe2db): as in
# near_lane_heavy-705, a vehicle braking for the ego waiting in lane 0 stopped inside the conflict
# zone, and the ego clearing the lane drove into it (it stood, the ego hit it). Fixed in the driver
# model: a driver braking for an ego standing in its lane stops before the zone (world/traffic.cpp).
# expect: completed
name: equal_lanes-2170
seed: 1613952851
traffic:
  flow_rate_vph: 1194.12
  desired_speed_sd_mps: 0.203211
  driver: {threshold_h_mps2: -0.460452, threshold_h_sd_mps2: 0.0224575, delay_threshold_s: 4.67835,
    delay_threshold_sd_s: 0.571763, reaction_time_min_s: 0.737239, reaction_time_max_s: 1.68737,
    noncompliant_share: 0.230568}
ego:
  distance_to_stop_line_m: 27.897
  speed_mps: 10.3691
  vehicle: {tyre_friction: 0.981194}

