# Soak finding (assets/studies/soak.yaml, run far_lane_heavy-553-icmp, build 31db197): holding
# in lane 0's zone before lane 2 (its hold before the next lane), the ego stood at its hold point
# and was asked each cycle for a 5 cm stop ahead, the floor of the stop distance; re-planned every
# cycle, the 5 cm stops crept its nose 4 cm into the band of lane 2's vehicle, which made that
# lane one the ego is in the way of, to be cleared, in front of a vehicle 20 m away at 12 m/s
# that could not stop for it: collision at 26.9 s. Fixed in the ICMP: a car that practically
# stands where it is asked to stop stands (planner/icmp/icmp_planner.cpp, StopWithin). It now
# crossed at 45.1 s, but with PET 0.88 s to vehicle 19, which had just passed through lane 2
# when the standing ego set off behind it; that run is far_lane_heavy-553-stop.yaml. Since the
# rolling approach while yielding (0dd5d36) this one crossed at 28.7 s with PET 1.51 s, and
# since the stop along the ego's own path (0130a3d) at 41.7 s with PET 1.17 s.
# expect: completed
# expect PET >= 1.0
name: far_lane_heavy-553
seed: 1956193898
traffic:
  flow_rate_vph: 1299.24
  desired_speed_sd_mps: 1.72839
  driver: {threshold_h_mps2: -0.387078, threshold_h_sd_mps2: 0.0773706, delay_threshold_s: 2.28467,
    delay_threshold_sd_s: 0.183372, reaction_time_min_s: 0.796678, reaction_time_max_s: 1.3627,
    noncompliant_share: 0.149697}
  lane_shares: [0.2, 0.3, 0.5]
ego:
  distance_to_stop_line_m: 19.9121
  speed_mps: 0.850945
  vehicle: {tyre_friction: 0.725947}
