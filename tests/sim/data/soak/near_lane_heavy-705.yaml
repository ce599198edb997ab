# Soak finding (assets/studies/soak.yaml, run near_lane_heavy-705-icmp, build edfe2db): the ego
# waited inside lane 0's zone with its nose in the lane; a vehicle braking for it stopped 2 m
# behind its nearest corner, inside the conflict zone the ego then swept through to leave the
# lane: collision at 31.2 s. Fixed in the driver model: a driver braking for the ego in its lane,
# still short of the conflict zone, stops before the zone (world/traffic.cpp).
# expect: completed
name: near_lane_heavy-705
seed: 105414264
traffic:
  flow_rate_vph: 1329.16
  desired_speed_sd_mps: 0.660507
  driver: {threshold_h_mps2: -0.441126, threshold_h_sd_mps2: 0.275695, delay_threshold_s: 2.77369,
    delay_threshold_sd_s: 0.672923, reaction_time_min_s: 0.708234, reaction_time_max_s: 0.922458,
    noncompliant_share: 0.184497}
  lane_shares: [0.5, 0.3, 0.2]
ego:
  distance_to_stop_line_m: 42.1925
  speed_mps: 0.100439
  vehicle: {tyre_friction: 0.760912}

