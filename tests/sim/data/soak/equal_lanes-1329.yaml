# Soak finding (assets/studies/soak.yaml, run equal_lanes-1329-icmp, build edfe2db): as in
# near_lane_heavy-705, a vehicle braking for the ego waiting in lane 0 stopped inside the conflict
# zone, and the ego clearing the lane drove into it (it stood, the ego hit it). Fixed in the driver
# model: a driver braking for an ego standing in its lane stops before the zone (world/traffic.cpp).
# expect: completed
name: equal_lanes-1329
seed: 1314134763
traffic:
  flow_rate_vph: 1242.05
  desired_speed_sd_mps: 1.18285
  driver: {threshold_h_mps2: -0.289364, threshold_h_sd_mps2: 0.147361, delay_threshold_s: 3.18192,
    delay_threshold_sd_s: 0.689283, reaction_time_min_s: 0.652749, reaction_time_max_s: 1.44688,
    noncompliant_share: 0.153187}
ego:
  distance_to_stop_line_m: 59.637
  speed_mps: 6.82559
  vehicle: {tyre_friction: 1.14744}

