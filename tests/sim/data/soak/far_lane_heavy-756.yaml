# Soak timeout (assets/studies/soak.yaml, run far_lane_heavy-756-icmp), one of the kind where a
# baseline crosses and the ICMP does not: at 1 724 veh/h, half of it in the far lane, the ego
# enters lane 0 and then holds before lane 1 for 50 s (its hold before the next lane), while gap
# acceptance, which waits at the hold point for a gap in every lane at once, crosses at 41 s. The
# ICMP's conservatism in dense flow, the open item of the ICMP issue (docs/results.md, Left open).
# Since 2026-12-25 the ICMP crosses here in 11.0 s, before lane 1's vehicle 11 from the first
# cycle on: rolling safety no longer calls a mismatch when that vehicle merely keeps less than
# t_PET,min behind the ego's clearing (planner.icmp.mismatch_margin_s 0; with 1 s, the earlier
# reading, the run still holds in the box and crosses at 54 s).
# expect: completed
name: far_lane_heavy-756
seed: 1118192919
traffic:
  flow_rate_vph: 1723.94
  desired_speed_sd_mps: 0.375405
  driver: {threshold_h_mps2: -0.414319, threshold_h_sd_mps2: 0.158044, delay_threshold_s: 4.45353,
    delay_threshold_sd_s: 0.506429, reaction_time_min_s: 0.720131, reaction_time_max_s: 1.13143,
    noncompliant_share: 0.138173}
  lane_shares: [0.2, 0.3, 0.5]
ego:
  distance_to_stop_line_m: 47.8488
  speed_mps: 10.9668
  vehicle: {tyre_friction: 0.882202}

