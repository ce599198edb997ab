# Tracking error of the executed (Bullet) against the planned motion, and the agreement of the
# kinematic (eq. 17) and Bullet drivability checks, as tyre friction and the controller's
# look-ahead change, for ICMP and the gap-acceptance baseline.
#   turnlab track assets/studies/tracking.yaml --jobs 2 --out out/track/tracking
# docs/tracking.md explains the outputs; docs/results.md has the latest figures.
name: tracking
scenario: default
planners: [icmp, gap]
seed: 606
scenarios: 2               # per sweep point: the same scenarios at every point
set:
  duration_s: 60
  traffic.driver.threshold_h_mps2: -0.15     # the paper's drivers, H_i ~ N(-0.15, 0.05) m/s^2
  traffic.driver.threshold_h_sd_mps2: 0.05   # (the defaults before 2026-12-21)
draw:
  traffic.flow_rate_vph: [500, 1300]
sweep:
  ego.vehicle.tyre_friction: [0.15, 0.2, 0.3, 1.0]
  ego.controller.lookahead_min_m: [1.5, 3.0]
