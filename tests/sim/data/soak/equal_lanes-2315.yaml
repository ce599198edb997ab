# Soak finding (assets/studies/soak.yaml, run equal_lanes-2315-icmp, build edfe2db): as in
# near_lane_heavy-705, a vehicle braking for the ego waiting in lane 0 stopped inside the conflict
# zone, and the ego clearing the lane drove into it (it stood, the ego hit it). Fixed in the driver
# model: a driver braking for an ego standing in its lane stops before the zone (world/traffic.cpp).
# expect: completed
name: equal_lanes-2315
seed: 1319052976
traffic:
  flow_rate_vph: 1302.51
  desired_speed_sd_mps: 0.976517
  driver: {threshold_h_mps2: -0.3169, threshold_h_sd_mps2: 0.0444786, delay_threshold_s: 3.94342,
    delay_threshold_sd_s: 0.188726, reaction_time_min_s: 0.517941, reaction_time_max_s: 1.70168,
    noncompliant_share: 0.11134}
ego:
  distance_to_stop_line_m: 52.0238
  speed_mps: 3.05513
  vehicle: {tyre_friction: 1.01718}

