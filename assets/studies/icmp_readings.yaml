# The ICMP's readings of steps 5 and 6 (docs/design.md) on the paper study's scenarios: the path's
# tangent at P_c (toward D, the default, or the turn's own) and the normalisation of W_1, W_2
# (pooled over each candidate's grid, the default, or on fixed ranges). ICMP only; the same seed
# and flow groups as paper.yaml, so the default point reproduces paper.yaml's ICMP rows.
#   turnlab study assets/studies/icmp_readings.yaml --jobs 2 --out out/studies/icmp_readings
# docs/results.md has the latest figures.
name: icmp_readings
scenario: default
planners: [icmp]
seed: 2024
scenarios: 50              # per flow group and sweep point
set:
  duration_s: 60
sweep:
  planner.icmp.path_tangent: [toward_d, turn]
  planner.icmp.speed.normalisation: [pooled, fixed]
cells:
  - name: low
    draw: {traffic.flow_rate_vph: [300, 800]}
  - name: medium
    draw: {traffic.flow_rate_vph: [801, 1200]}
  - name: high
    draw: {traffic.flow_rate_vph: [1201, 1600]}
