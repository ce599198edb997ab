# Re-calibration of the oncoming drivers' threshold H_i ~ N(mean, sd) against the recorded GL
# yields (docs/real-data.md, "The driver model against the recorded drivers"): the runs of
# yield_curve.yaml at six threshold distributions, each sweep point's tracks.csv read back by
# `turnlab data import` and fitted by `turnlab intent eval --fit-drivers` like the recorded pairs.
#   turnlab study assets/studies/driver_calibration.yaml --jobs 2 --keep-logs --no-figures --out OUT
#   turnlab data import --tracks OUT/runs/all-p0-*/tracks.csv --map empty.osm --out OUT/p0
name: driver_calibration
scenario: default
planners: [icmp, pf, gap]
seed: 2027
scenarios: 60
set:
  duration_s: 60
  intersection.exit_length_m: 120
  simulation.run_out_m: 110
draw:
  traffic.flow_rate_vph: [300, 1600]
sweep:                       # p0 (1, 0.5), p1 (1, 1.5), p2 (2, 0.5), p3 (2, 1.5), p4 (3, 0.5), p5 (3, 1.5)
  traffic.driver.threshold_h_mps2: [1.0, 2.0, 3.0]
  traffic.driver.threshold_h_sd_mps2: [0.5, 1.5]
