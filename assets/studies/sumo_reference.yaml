# SUMO's left-turner (turnlab peer sumo, docs/sumo.md) on the set-up of issue 15's reference:
# a 90 s two-phase cycle (38 s green, 5 s yellow, 2 s all red), permitted left turns, 600 / 1000 /
# 1400 veh/h over three oncoming lanes and an empty road, the ego 50 m before its stop line,
# travel time to 50 m past the exit line D, the ego's start swept over the cycle (9 signal
# offsets), 5 scenarios (seeds) per flow.
#   turnlab study assets/studies/sumo_reference.yaml --jobs 2 --no-figures --out out/studies/sumo_reference
name: sumo_reference
scenario: default
planners: [sumo]
seed: 15
scenarios: 5
set:
  duration_s: 240
  intersection.exit_length_m: 60
  ego.distance_to_stop_line_m: 50
  signal.enabled: true
  signal.cycle_s: 90
  signal.green_s: 38
  signal.yellow_s: 5
  signal.all_red_s: 2
  simulation.run_out_m: 50
  traffic.driver.threshold_h_mps2: -0.15     # the paper's drivers, H_i ~ N(-0.15, 0.05) m/s^2
  traffic.driver.threshold_h_sd_mps2: 0.05   # (the defaults before 2026-12-21)
cells:
  - {name: free, set: {traffic.flow_rate_vph: 0}}
  - {name: q600, set: {traffic.flow_rate_vph: 600}}
  - {name: q1000, set: {traffic.flow_rate_vph: 1000}}
  - {name: q1400, set: {traffic.flow_rate_vph: 1400}}
sweep:
  signal.offset_s: [0, 10, 20, 30, 40, 50, 60, 70, 80]
