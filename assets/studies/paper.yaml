# The paper's statistical comparison (§5.3, Table 2, Figs. 13-16): left turns against oncoming
# flows in three groups, each scenario run by ICMP, the potential-field and the gap-acceptance
# planner with the same seed, so the same oncoming population and initial states.
#   turnlab study assets/studies/paper.yaml --jobs 2 --out out/studies/paper
# docs/studies.md explains the fields; docs/results.md has the latest figures.
name: paper
scenario: default
planners: [icmp, pf, gap]
seed: 2024
scenarios: 50              # per flow group
set:
  duration_s: 60           # a run that has not crossed by then is a timeout (censored)
  traffic.driver.threshold_h_mps2: -0.15     # the paper's drivers, H_i ~ N(-0.15, 0.05) m/s^2
  traffic.driver.threshold_h_sd_mps2: 0.05   # (the defaults before 2026-12-21)
cells:                     # the flow groups of §5.3, drawn uniformly per scenario
  - name: low
    draw: {traffic.flow_rate_vph: [300, 800]}
  - name: medium
    draw: {traffic.flow_rate_vph: [801, 1200]}
  - name: high
    draw: {traffic.flow_rate_vph: [1201, 1600]}
case: {cell: medium, scenario: 0, planner: icmp}   # kept whole for Fig. 12
