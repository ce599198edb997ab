# Soak finding (assets/studies/soak.yaml, run far_lane_heavy-553-icmp on 2000f55), with the
# approach of that build pinned (planner.icmp.approach_speed_mps: 0, the least-jerk stop at the
# hold point; far_lane_heavy-553.yaml is the same run with the default). Standing off the
# nominal path, turned in lane 0's zone, the ego set off at 37.7 s behind vehicle 19 and entered
# the area it shares with it 0.88 s after the vehicle had left it: the ICMP had dropped vehicle
# 19 from the vehicles that matter once its rear was past lane 2's nominal conflict zone, but
# the ego, off the nominal path, crosses lane 2 further along, where the vehicle still was.
# Fixed in the ICMP: off the nominal path, a lane's zone ends where the ego's own path leaves
# the lane (planner/icmp/icmp_planner.cpp, SelectVehicles). It then crossed at 45.8 s with PET
# 1.18 s (f3cc11c). Since the stop runs along the ego's own path (0130a3d) the run no longer
# reaches that state: 25.3 s, PET 1.51 s, with or without the fix (docs/reliability.md).
# expect: completed
# expect PET >= 1.0
name: far_lane_heavy-553-stop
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
planner:
  icmp:
    approach_speed_mps: 0
