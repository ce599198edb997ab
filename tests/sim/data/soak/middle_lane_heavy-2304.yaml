# Soak finding (assets/studies/soak.yaml, run middle_lane_heavy-2304-icmp, build edfe2db): the ego
# inside lane 0's zone crept to 0.1 m short of lane 1's, which the hold before the next lane then
# counted as entered; it planned its stop before lane 2 and drove into lane 1 ahead of the vehicle
# there: collision at 26.5 s. Fixed in the ICMP: a lane whose zone the footprint has not reached
# is one to hold before, with the shortest smooth stop when the car is too close for a
# comfortable one (planner/icmp/icmp_planner.cpp, HoldBeforeNextLane).
# expect: completed
name: middle_lane_heavy-2304
seed: 1431726977
traffic:
  flow_rate_vph: 536.786
  desired_speed_sd_mps: 0.146744
  driver: {threshold_h_mps2: 0.0968877, threshold_h_sd_mps2: 0.277507, delay_threshold_s: 4.59639,
    delay_threshold_sd_s: 0.298315, reaction_time_min_s: 0.534783, reaction_time_max_s: 1.12009,
    noncompliant_share: 0.0731991}
  lane_shares: [0.25, 0.5, 0.25]
ego:
  distance_to_stop_line_m: 48.2861
  speed_mps: 3.82157
  vehicle: {tyre_friction: 1.16365}

