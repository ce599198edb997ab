# Soak finding (assets/studies/soak.yaml, run middle_lane_heavy-1978-icmp, build 4df1250): as in
# far_lane_heavy-1459, the ego went on into lane 2 from its edge; the vehicle there had stopped
# for it, and the ego's turn swept into it (collision at 17.9 s). Fixed by the same rule.
# expect: completed
name: middle_lane_heavy-1978
seed: 674561454
traffic:
  flow_rate_vph: 986.831
  desired_speed_sd_mps: 1.48526
  driver: {threshold_h_mps2: -0.113619, threshold_h_sd_mps2: 0.190083, delay_threshold_s: 3.47252,
    delay_threshold_sd_s: 0.436008, reaction_time_min_s: 0.54261, reaction_time_max_s: 1.46487,
    noncompliant_share: 0.218653}
  lane_shares: [0.25, 0.5, 0.25]
ego:
  distance_to_stop_line_m: 35.5448
  speed_mps: 8.39889
  vehicle: {tyre_friction: 1.0804}

