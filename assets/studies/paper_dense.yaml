# The paper's comparison in its two denser flow groups on four times as many scenarios, with
# another seed: where the paper study's 50 scenarios per group leave the ICMP and the potential
# field within a run or two of each other, this says which way the difference goes.
#   turnlab study assets/studies/paper_dense.yaml --jobs 2 --out out/studies/paper_dense
# docs/results.md has the latest figures.
name: paper_dense
scenario: default
planners: [icmp, pf, gap]
seed: 77
scenarios: 200             # per flow group
set:
  duration_s: 60
  traffic.driver.threshold_h_mps2: -0.15     # the paper's drivers, as paper.yaml
  traffic.driver.threshold_h_sd_mps2: 0.05
cells:
  - name: medium
    draw: {traffic.flow_rate_vph: [801, 1200]}
  - name: high
    draw: {traffic.flow_rate_vph: [1201, 1600]}
