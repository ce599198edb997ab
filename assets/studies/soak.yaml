# Soak: 10 000 randomised runs of the ICMP (docs/reliability.md). Each scenario draws its flow
# (up to 1800 veh/h), the drivers' heterogeneity (mean and spread of the yield threshold H, the
# yield delay), the share of drivers that never yield, their reaction times, the ego's start
# (distance to the stop line and speed) and its tyre friction; the four cells split the flow over
# the three crossed lanes differently. Every collision, timeout or error is a finding.
#   turnlab study assets/studies/soak.yaml --jobs 2 --no-figures --out out/studies/soak
# or in shards (one per machine or per session), merged afterwards:
#   turnlab study assets/studies/soak.yaml --shard 1/50 --no-figures --out out/soak/1
#   turnlab study merge out/soak/* --out out/studies/soak --no-figures
name: soak
scenario: default
planners: [icmp]
seed: 2026
scenarios: 2500            # per cell: 4 cells, 10 000 runs
set:
  duration_s: 60
draw:
  traffic.flow_rate_vph: [100, 1800]
  traffic.driver.threshold_h_mps2: [-0.5, 0.2]
  traffic.driver.threshold_h_sd_mps2: [0.0, 0.3]
  traffic.driver.delay_threshold_s: [2.0, 5.0]
  traffic.driver.delay_threshold_sd_s: [0.0, 1.0]
  traffic.driver.noncompliant_share: [0.0, 0.3]
  traffic.driver.reaction_time_min_s: [0.3, 0.8]
  traffic.driver.reaction_time_max_s: [0.9, 2.0]
  traffic.desired_speed_sd_mps: [0.0, 2.0]
  ego.distance_to_stop_line_m: [10, 60]
  ego.speed_mps: [0, 12]
  ego.vehicle.tyre_friction: [0.6, 1.2]
cells:
  - name: equal_lanes
  - name: near_lane_heavy
    set: {traffic.lane_shares: [0.5, 0.3, 0.2]}
  - name: far_lane_heavy
    set: {traffic.lane_shares: [0.2, 0.3, 0.5]}
  - name: middle_lane_heavy
    set: {traffic.lane_shares: [0.25, 0.5, 0.25]}
