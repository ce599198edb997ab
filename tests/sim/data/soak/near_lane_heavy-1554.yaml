# Soak timeout (assets/studies/soak.yaml, run near_lane_heavy-1554-icmp), one of the kind most
# of the soak's timeouts are: at 1 619 veh/h (half of it in the near lane) no planner crosses in
# the 60 s: gap acceptance and the potential field time out on the same scenario too. The
# traffic offers no gap that a crossing with PET >= 1 s and TTC >= 1.5 s can take; explained, not a
# fault. If a planner change makes the ICMP cross here, this line becomes 'completed'.
# expect: timeout
name: near_lane_heavy-1554
seed: 392314589
traffic:
  flow_rate_vph: 1618.52
  desired_speed_sd_mps: 1.9507
  driver: {threshold_h_mps2: -0.104373, threshold_h_sd_mps2: 0.175152, delay_threshold_s: 3.90483,
    delay_threshold_sd_s: 0.596599, reaction_time_min_s: 0.765638, reaction_time_max_s: 1.13857,
    noncompliant_share: 0.0238493}
  lane_shares: [0.5, 0.3, 0.2]
ego:
  distance_to_stop_line_m: 41.3473
  speed_mps: 6.04679
  vehicle: {tyre_friction: 0.914676}

