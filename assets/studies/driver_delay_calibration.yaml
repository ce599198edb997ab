# The oncoming drivers' yield-delay threshold delta_i against the recorded GL yields
# (docs/real-data.md, "The driver model against the recorded drivers"): the runs of
# yield_curve.yaml with the fitted thresholds H_i ~ N(5.2, 2.8) m/s^2 at four mean delay
# thresholds, each sweep point's tracks.csv read back by `turnlab data import`.
#   turnlab study assets/studies/driver_delay_calibration.yaml --jobs 2 --keep-logs --no-figures --out OUT
#   turnlab data import --tracks OUT/runs/all-p0-*/tracks.csv --map empty.osm --out OUT/p0
name: driver_delay_calibration
scenario: default
planners: [icmp, pf, gap]
seed: 2027
scenarios: 100
set:
  duration_s: 60
  intersection.exit_length_m: 120
  simulation.run_out_m: 110
  traffic.driver.threshold_h_mps2: 5.2
  traffic.driver.threshold_h_sd_mps2: 2.8
draw:
  traffic.flow_rate_vph: [300, 1600]
sweep:                       # p0 0 s, p1 1 s, p2 2 s, p3 3.39 s (the paper's)
  traffic.driver.delay_threshold_s: [0.0, 1.0, 2.0, 3.39]
