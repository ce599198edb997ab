# The paper's comparison (paper.yaml: the same flow groups, scenarios, seeds and planners) with
# the oncoming drivers re-calibrated to the recorded GL drivers instead of the paper's H_i ~
# N(-0.15, 0.05) m/s^2 (docs/real-data.md, docs/results.md). The ICMP still predicts with the
# paper's H = -0.15 m/s^2 (planner.icmp.threshold_h_mps2).
#   turnlab study assets/studies/paper_recorded_drivers.yaml --jobs 2 --out out/studies/paper_recorded_drivers
name: paper_recorded_drivers
scenario: default
planners: [icmp, pf, gap]
seed: 2024
scenarios: 50              # per flow group
set:
  duration_s: 60           # a run that has not crossed by then is a timeout (censored)
  traffic.driver.threshold_h_mps2: 5.2       # the drivers fitted to GL's recorded yields,
  traffic.driver.threshold_h_sd_mps2: 2.8    # H_i ~ N(5.2, 2.8) m/s^2 (the defaults since 2026-12-21)
cells:                     # the flow groups of §5.3, drawn uniformly per scenario
  - name: low
    draw: {traffic.flow_rate_vph: [300, 800]}
  - name: medium
    draw: {traffic.flow_rate_vph: [801, 1200]}
  - name: high
    draw: {traffic.flow_rate_vph: [1201, 1600]}
case: {cell: medium, scenario: 0, planner: icmp}   # kept whole for Fig. 12
