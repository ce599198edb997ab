# Soak finding (assets/studies/soak.yaml, run middle_lane_heavy-1316-icmp, build 0130a3d): at
# 251 veh/h the GO plan before vehicle 2, planned at 5.3 s while the ego rolled toward the hold
# point, had a path that passed P_c within kappa_max but then looped: up the oncoming lanes to
# y = 22 m, round to the east and back west. The plan was kept and cleared along; the ego drove
# 20 m up the oncoming lanes (PET -2.53 s, min TTC 0 s, no collision) and timed out. Fixed in the
# ICMP: a path that turns by more than 2.6 rad (150 degrees) in all is rejected as a loop
# (planner/icmp/icmp_planner.cpp, BuildPath). It now crosses at 18.6 s with PET 1.59 s.
# expect: completed
# expect PET >= 1.0
name: middle_lane_heavy-1316
seed: 1330314487
traffic:
  flow_rate_vph: 251.312
  desired_speed_sd_mps: 0.876348
  driver: {threshold_h_mps2: 0.0425646, threshold_h_sd_mps2: 0.275063, delay_threshold_s: 3.01536,
    delay_threshold_sd_s: 0.0854979, reaction_time_min_s: 0.74235, reaction_time_max_s: 1.98941,
    noncompliant_share: 0.277828}
  lane_shares: [0.25, 0.5, 0.25]
ego:
  distance_to_stop_line_m: 55.5664
  speed_mps: 5.94192
  vehicle: {tyre_friction: 0.884982}
