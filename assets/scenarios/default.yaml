# Medium-flow unprotected left turn: the scenario `turnlab demo` runs (embedded in the binary).
#
# The ego approaches from the south, heading north, in the inner approach lane and turns left
# into the west leg during the permitted phase, across three oncoming through lanes carrying
# 1000 veh/h in total (the paper's "medium" group, 801-1200 veh/h). Every key is optional:
# what is left out keeps the default listed in docs/scenario-format.md.
name: default
seed: 1              # seed of every random stream (headways, desired speeds, driver traits)
duration_s: 60.0     # [s] simulated time before the run times out

intersection:        # four legs, frame: origin at the centre, x east, y north
  approach_lanes: 3      # incoming lanes per leg
  exit_lanes: 3          # outgoing lanes per leg
  lane_width_m: 3.5      # [m]
  median_width_m: 2.0    # [m] between the two directions of a road
  approach_length_m: 150.0  # [m] simulated length of each leg before its stop line
  ego_lane: 0            # ego approach lane, 0 = next to the median
  exit_lane: 0           # ego exit lane on the west leg, 0 = next to the median
  oncoming_lanes: 3      # oncoming through lanes the ego crosses

traffic:
  flow_rate_vph: 1000.0  # [veh/h] total over the three crossed lanes, split equally
  min_headway_s: 1.2     # [s] shift of the exponential headways in each lane
  desired_speed_sd_mps: 1.0  # [m/s] spread of desired speeds around idm.desired_speed_mps
  idm:                   # car following (Treiber et al. 2000)
    desired_speed_mps: 13.9  # [m/s] v0 (50 km/h)
    time_headway_s: 1.5      # [s] T
    max_accel_mps2: 1.0      # [m/s^2] a
    comfort_decel_mps2: 1.5  # [m/s^2] b
    min_gap_m: 2.0           # [m] s0
  driver:                # yield/preempt model (paper section 4.2)
    threshold_h_mps2: 5.2     # [m/s^2] mean H: yield when the cooperative accel exceeds it,
    threshold_h_sd_mps2: 2.8  # [m/s^2] spread of H over drivers: fitted to recorded drivers
                              # (docs/real-data.md; the paper's -0.15 and 0.05 in paper.yaml)
    delay_threshold_s: 3.39   # [s] mean yield-delay threshold
    reaction_time_min_s: 0.5  # [s] reaction times are uniform in [min, max]
    reaction_time_max_s: 1.5  # [s]
    noncompliant_share: 0.0   # share of drivers that never yield

ego:
  distance_to_stop_line_m: 25.0  # [m] front bumper before the stop line at t = 0
  speed_mps: 8.0                 # [m/s] initial speed

planner:
  name: icmp             # the intended cooperative motion planner (--planner gap: the baseline)
  gap:
    critical_gap_s: 4.5  # [s] HCM critical gap for a permitted left turn

simulation:
  physics_dt_s: 0.01     # [s] 100 Hz physics
  planning_dt_s: 0.1     # [s] 10 Hz planning
  record_dt_s: 0.1       # [s] 10 Hz tracks.csv
