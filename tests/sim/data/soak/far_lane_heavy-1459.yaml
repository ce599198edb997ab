# Soak finding (assets/studies/soak.yaml, run far_lane_heavy-1459-icmp, build 4df1250): holding
# in lane 1 with its nose 0.3 m short of lane 2's zone (inside the lane's painted edge, outside
# the band the lane's vehicles sweep), the ego counted lane 2 as entered by the lane's edge and
# went on ahead of a vehicle at 11.5 m/s (collision at 18.9 s). Fixed in the ICMP: the hold
# before the next lane asks whether the footprint is in the way of each vehicle (within its own
# width + 0.3 m of its path, where its driver stops for a car), not where the lane's edge is.
# expect: completed
name: far_lane_heavy-1459
seed: 1508599806
traffic:
  flow_rate_vph: 452.718
  desired_speed_sd_mps: 1.38252
  driver: {threshold_h_mps2: 0.055039, threshold_h_sd_mps2: 0.0911025, delay_threshold_s: 4.40112,
    delay_threshold_sd_s: 0.835849, reaction_time_min_s: 0.438666, reaction_time_max_s: 1.25283,
    noncompliant_share: 0.122621}
  lane_shares: [0.2, 0.3, 0.5]
ego:
  distance_to_stop_line_m: 54.9495
  speed_mps: 8.07575
  vehicle: {tyre_friction: 1.09802}

