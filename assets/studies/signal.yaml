# Permitted left turns at a fixed-time two-phase signal (docs/design.md, "Signals"): the 90 s
# cycle of the paper's site, 38 s green, 5 s yellow and 2 s all red per phase; the ego starts
# 50 m before its stop line and the run goes on 50 m past the exit line D, the lines of
# travel_time_far_s (docs/metrics.md). Each scenario draws the instant of the cycle at which the
# ego starts (offset_s uniform over the cycle), so the isolated turns sweep the whole cycle;
# ICMP, PF and gap acceptance drive the same scenarios, and SUMO's left-turner (docs/sumo.md)
# turns on them.
#   turnlab study assets/studies/signal.yaml --jobs 2 --out out/studies/signal
# docs/results.md has the latest table.
name: signal
scenario: default
planners: [icmp, pf, gap, sumo]
seed: 2026
scenarios: 20              # per flow
set:
  duration_s: 150          # up to a whole red and a whole green on arrival, with margin
  intersection.exit_length_m: 60   # 56 m of exit leg past D for the 50 m run-out
  simulation.run_out_m: 50
  ego.distance_to_stop_line_m: 50
  ego.speed_mps: 8
  signal.enabled: true
  signal.cycle_s: 90
  signal.green_s: 38
  signal.yellow_s: 5
  signal.all_red_s: 2
  traffic.driver.threshold_h_mps2: -0.15     # the paper's drivers, H_i ~ N(-0.15, 0.05) m/s^2
  traffic.driver.threshold_h_sd_mps2: 0.05   # (the defaults before 2026-12-21)
draw:
  signal.offset_s: [0, 90]   # the ego's arrival over the whole cycle
cells:
  - name: q600
    set: {traffic.flow_rate_vph: 600}
  - name: q1000
    set: {traffic.flow_rate_vph: 1000}
  - name: q1400
    set: {traffic.flow_rate_vph: 1400}
case: {cell: q1000, scenario: 0, planner: icmp}
