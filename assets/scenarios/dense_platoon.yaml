# The paper's high-density case (Fig. 11, section 5.2): a dense oncoming platoon, listed
# explicitly, with no random flow. Every vehicle is on the road at t = 0 at its desired speed.
#
# Arrival of each front bumper at its lane's conflict point at constant speed, in seconds:
#   lane 2 (outer):  2.4                          13.8
#   lane 1:          1.5   3.7                    14.2
#   lane 0 (inner):  2.5   4.9  |  9.7   12.1            <- "418" at 4.9 s, "419" at 9.7 s
# The inner lane's headway between the paper's Veh. 418 and Veh. 419 is 4.8 s; the ego,
# waiting in the turning box once 418 has passed, sees 419 arrive at its conflict zone about
# 3.6 s later: below the 4.5 s critical gap, so the gap-acceptance planner
# refuses it and waits for the whole platoon, as the paper's PF planner did. The ICMP planner
# takes it by making 419 the cooperating vehicle: with the ego keeping on toward the conflict
# point, 419's cooperative acceleration (eq. 3) stays above H = -0.15 m/s^2, and 419 yields by
# slowing down (Fig. 12). tests/sim/dense_platoon_test.cpp checks both.
name: dense_platoon
seed: 1              # seed of the drawn driver traits (reaction time, H_i, delta_i)
duration_s: 60.0     # [s] simulated time before the run times out

intersection:
  approach_length_m: 200.0  # [m] long enough for the platoon's tail

traffic:
  flow_rate_vph: 0.0     # [veh/h] no random flow: only the vehicles listed below
  idm:
    time_headway_s: 1.0  # [s] IDM T: dense-platoon drivers keep short headways (default 1.5)
  driver:                # the paper's drivers, H_i ~ N(-0.15, 0.05) m/s^2 (the defaults are
    threshold_h_mps2: -0.15     # fitted to recorded drivers, docs/real-data.md)
    threshold_h_sd_mps2: 0.05
  vehicles:              # distance_to_stop_line_m [m] of the front bumper; speeds [m/s]
    - {lane: 1, distance_to_stop_line_m: 5.0, speed_mps: 13.0, desired_speed_mps: 13.0}
    - {lane: 1, distance_to_stop_line_m: 34.0, speed_mps: 13.0, desired_speed_mps: 13.0}
    - {lane: 1, distance_to_stop_line_m: 170.0, speed_mps: 13.0, desired_speed_mps: 13.0}
    - {lane: 2, distance_to_stop_line_m: 18.0, speed_mps: 13.0, desired_speed_mps: 13.0}
    - {lane: 2, distance_to_stop_line_m: 165.0, speed_mps: 13.0, desired_speed_mps: 13.0}
    - {lane: 0, distance_to_stop_line_m: 15.0, speed_mps: 12.5, desired_speed_mps: 12.5}
    - {lane: 0, distance_to_stop_line_m: 45.0, speed_mps: 12.5, desired_speed_mps: 12.5}   # 418
    - {lane: 0, distance_to_stop_line_m: 105.0, speed_mps: 12.5, desired_speed_mps: 12.5}  # 419
    - {lane: 0, distance_to_stop_line_m: 135.0, speed_mps: 12.5, desired_speed_mps: 12.5}

ego:
  distance_to_stop_line_m: 25.0  # [m] front bumper before the stop line at t = 0
  speed_mps: 8.0                 # [m/s] initial speed

planner:
  name: icmp             # the intended cooperative motion planner (run --planner gap to compare)
