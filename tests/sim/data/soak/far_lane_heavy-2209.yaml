# Soak finding (assets/studies/soak.yaml, run far_lane_heavy-2209-icmp, build 0c4ea8a): a vehicle
# that had stopped for the ego inside lane 0's conflict zone stood in the ego's path; the ego,
# clearing the lane (a motion without the TTC check), drove into it (collision at 41.7 s). Fixed
# in the ICMP: a clearing motion that would drive the footprint into a vehicle standing now stops
# 0.5 m short of it. The vehicle waits for the ego and the ego for it until the run ends at 60 s
# (1 464 veh/h): a timeout, no collision.
# expect: timeout
name: far_lane_heavy-2209
seed: 1095203238
traffic:
  flow_rate_vph: 1463.96
  desired_speed_sd_mps: 0.315243
  driver: {threshold_h_mps2: 0.0086993, threshold_h_sd_mps2: 0.106571, delay_threshold_s: 3.80927,
    delay_threshold_sd_s: 0.979237, reaction_time_min_s: 0.704059, reaction_time_max_s: 1.21469,
    noncompliant_share: 0.207205}
  lane_shares: [0.2, 0.3, 0.5]
ego:
  distance_to_stop_line_m: 12.5916
  speed_mps: 6.56194
  vehicle: {tyre_friction: 1.02523}

