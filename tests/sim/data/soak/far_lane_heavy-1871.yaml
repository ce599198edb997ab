# Soak finding (assets/studies/soak.yaml, run far_lane_heavy-1871-icmp, build edfe2db): the ego
# stood in lane 0 with its nose a few centimetres into lane 1's zone; the hold before the next lane
# counted lane 1 as entered and the ego went on into it ahead of a vehicle at 11.6 m/s (58.3 s).
# Fixed in the ICMP: a lane counts as entered once the footprint is in the way of its vehicles
# (within their width + 0.3 m of their path); a vehicle passes a nose that shallow. At 1 629 veh/h
# the ego then waits there until the run ends at 60 s: a timeout, no collision.
# expect: timeout
name: far_lane_heavy-1871
seed: 1663395646
traffic:
  flow_rate_vph: 1628.62
  desired_speed_sd_mps: 0.910624
  driver: {threshold_h_mps2: 0.12307, threshold_h_sd_mps2: 0.022842, delay_threshold_s: 2.68969,
    delay_threshold_sd_s: 0.372945, reaction_time_min_s: 0.315898, reaction_time_max_s: 1.23457,
    noncompliant_share: 0.268078}
  lane_shares: [0.2, 0.3, 0.5]
ego:
  distance_to_stop_line_m: 20.4969
  speed_mps: 4.64848
  vehicle: {tyre_friction: 1.16286}

