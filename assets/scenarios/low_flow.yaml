# Low-flow unprotected left turn: 400 veh/h over the three oncoming lanes (the paper's "low"
# group, 0-800 veh/h). Gaps above the 4.5 s critical gap are common, so the ego usually turns
# with little or no waiting. Everything not listed keeps its default (docs/scenario-format.md).
name: low_flow
seed: 1              # seed of every random stream
duration_s: 60.0     # [s] simulated time before the run times out

traffic:
  flow_rate_vph: 400.0   # [veh/h] total over the three crossed lanes, split equally
  min_headway_s: 1.2     # [s] shift of the exponential headways in each lane

ego:
  distance_to_stop_line_m: 25.0  # [m] front bumper before the stop line at t = 0
  speed_mps: 8.0                 # [m/s] initial speed

planner:
  name: icmp             # the intended cooperative motion planner (--planner gap: the baseline)
