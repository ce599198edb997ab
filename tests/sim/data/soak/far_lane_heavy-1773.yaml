# Soak finding (assets/studies/soak.yaml, run far_lane_heavy-1773-icmp, build edfe2db): inside a
# zone, the hold before the next lane skipped a lane the footprint was a few centimetres short of,
# as in middle_lane_heavy-2304, and the ego drove into lane 2 ahead of a vehicle at 11.4 m/s.
# Fixed in the ICMP's hold before the next lane (planner/icmp/icmp_planner.cpp).
# expect: completed
name: far_lane_heavy-1773
seed: 1851108770
traffic:
  flow_rate_vph: 913.377
  desired_speed_sd_mps: 1.58519
  driver: {threshold_h_mps2: -0.241786, threshold_h_sd_mps2: 0.10666, delay_threshold_s: 3.00552,
    delay_threshold_sd_s: 0.519512, reaction_time_min_s: 0.315215, reaction_time_max_s: 1.27602,
    noncompliant_share: 0.0407144}
  lane_shares: [0.2, 0.3, 0.5]
ego:
  distance_to_stop_line_m: 37.0685
  speed_mps: 3.83683
  vehicle: {tyre_friction: 0.674332}

