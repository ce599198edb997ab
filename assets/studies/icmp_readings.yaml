# The ICMP's readings of steps 6 and 11 (docs/design.md) on the paper study's scenarios, each
# against the earlier one: the speed profile after P_c (ramp to 8 m/s, or the comfortable profile
# to D, also tried as a whole motion), the normalisation of W_1, W_2 (pooled over each
# candidate's grid, or fixed on [0, jerk_max^2 T_max] and [0, T_max]) and the clearing step
# (unchecked, or checked). The path's tangent is the turn's (the default) throughout. ICMP only;
# the same seed and flow groups as paper.yaml, so the point comfort/fixed/checked reproduces
# paper.yaml's ICMP rows.
#   turnlab study assets/studies/icmp_readings.yaml --jobs 2 --out out/studies/icmp_readings
# docs/results.md has the latest figures.
name: icmp_readings
scenario: default
planners: [icmp]
seed: 2024
scenarios: 50              # per flow group and sweep point
set:
  duration_s: 60
  traffic.driver.threshold_h_mps2: -0.15     # the paper's drivers, H_i ~ N(-0.15, 0.05) m/s^2
  traffic.driver.threshold_h_sd_mps2: 0.05   # (the defaults before 2026-12-21)
sweep:
  planner.icmp.speed_to_d: [ramp, comfort]
  planner.icmp.speed.normalisation: [pooled, fixed]
  planner.icmp.clearing: [unchecked, checked]
cells:
  - name: low
    draw: {traffic.flow_rate_vph: [300, 800]}
  - name: medium
    draw: {traffic.flow_rate_vph: [801, 1200]}
  - name: high
    draw: {traffic.flow_rate_vph: [1201, 1600]}
