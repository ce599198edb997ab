# Soak finding (assets/studies/soak.yaml, run far_lane_heavy-2209-icmp, build 0c4ea8a): a vehicle
# that had stopped for the ego inside lane 0's conflict zone stood in the ego's path; the ego,
# clearing the lane (a motion without the TTC check), drove into it (collision at 41.7 s). Fixed
# in the ICMP: a clearing motion that would drive the footprint into a vehicle standing now stops
# 0.5 m short of it. The vehicle then waited for the ego and the ego for it until the run ended
# at 60 s (1 464 veh/h): a timeout, no collision. Since 2026-12-25 (the ICMP's cooperation
# changes, and a car that stands where it is asked to stop standing instead of creeping 5 cm a
# cycle) the run takes another course: the ego holds in lane 0 standing, goes before vehicle 19
# at 24.4 s and crosses at 29.0 s with PET 1.75 s; the stop for a standing vehicle stays.
# expect: completed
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

