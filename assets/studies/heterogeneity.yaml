# Intention prediction (Table 1) against driver heterogeneity: the spread of the drivers'
# yield thresholds H_i and the share of drivers that never yield. The ICMP predicts with the
# mean H; the more the drivers differ from it, the more its predictions should miss.
#   turnlab study assets/studies/heterogeneity.yaml --jobs 2 --out out/studies/heterogeneity
name: heterogeneity
scenario: default
planners: [icmp]
seed: 77
scenarios: 25              # per sweep point
set:
  duration_s: 60
  traffic.driver.threshold_h_mps2: -0.15     # the paper's mean H_i (the default before 2026-12-21)
draw:
  traffic.flow_rate_vph: [600, 1400]
sweep:
  traffic.driver.threshold_h_sd_mps2: [0.0, 0.1, 0.3]
  traffic.driver.noncompliant_share: [0.0, 0.15, 0.3]
