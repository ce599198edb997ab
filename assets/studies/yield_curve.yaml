# The simulated drivers' yield curve, measured like the recorded one (docs/real-data.md, "The
# driver model against the recorded drivers"): the paper study's flows, every scenario run by
# icmp, pf and gap, each run going on 110 m past the exit line D so that the oncoming vehicles
# the ego met reach the conflict point, their tracks.csv read back by `turnlab data import`.
#   turnlab study assets/studies/yield_curve.yaml --jobs 2 --keep-logs --no-figures --out OUT
#   turnlab data import --tracks OUT/runs/paper_drivers-*/tracks.csv --map empty.osm --out ...
name: yield_curve
scenario: default
planners: [icmp, pf, gap]
seed: 2027
scenarios: 100             # per cell
set:
  duration_s: 60
  intersection.exit_length_m: 120
  simulation.run_out_m: 110
draw:
  traffic.flow_rate_vph: [300, 1600]
cells:
  - name: paper_drivers    # the paper's H_i ~ N(-0.15, 0.05) m/s^2 (the defaults before 2026-12-21)
    set: {traffic.driver.threshold_h_mps2: -0.15, traffic.driver.threshold_h_sd_mps2: 0.05}
  - name: recorded_drivers # H_i ~ N(5.2, 2.8) m/s^2, fitted to GL (the defaults since 2026-12-21)
    set: {traffic.driver.threshold_h_mps2: 5.2, traffic.driver.threshold_h_sd_mps2: 2.8}
