# The paper's high-density case (Fig. 11, section 5.2): a dense oncoming platoon, listed
# explicitly, with no random flow. Every listed vehicle is on the road at t = 0, cruising in
# IDM equilibrium behind its leader (zero acceleration at t = 0: each follower's desired speed
# is the one whose free-road term balances its gap), so the arrival times below hold while no
# one interacts with the ego.
#
# Arrival of each front bumper at its lane's conflict point (constant speed), in seconds:
#   lane 2 (outer):  2.3  4.7
#   lane 1:          1.2  3.5  5.8
#   lane 0 (inner):  3.6  5.9  |  9.3  11.6        <- "418" arrives at 5.9, "419" at 9.3
# Within a lane the headways are 2.3-2.4 s; over all lanes no two arrivals are more than 3.4 s
# apart until the last vehicle has passed. The one larger gap, 3.4 s in the inner lane between
# the paper's Veh. 418 and Veh. 419, is below the 4.5 s critical gap, so the gap-acceptance
# planner refuses it and waits in the turning box for the whole platoon (as the paper's PF
# planner did). A cooperative planner can take it: lanes 1 and 2 are clear from about 6.5 s on,
# and at about t = 5.5 s Veh. 419 is some 47 m from its conflict point at 12.5 m/s, so an ego
# that keeps moving toward the conflict point shows it a cooperative acceleration a_c (eq. 3)
# above its threshold H = -0.15 m/s^2 and it yields by slowing down a little.
# To be tuned against the ICMP planner (issue 3).
name: dense_platoon
seed: 1              # seed of the drawn driver traits (reaction time, H_i, delta_i)
duration_s: 60.0     # [s] simulated time before the run times out

traffic:
  flow_rate_vph: 0.0     # [veh/h] no random flow: only the vehicles listed below
  idm:
    time_headway_s: 1.0  # [s] IDM T: dense-platoon drivers keep short headways (default 1.5)
  vehicles:              # distance_to_stop_line_m [m] of the front bumper; speeds [m/s]
    # lane 1 (middle), 13 m/s, headways 2.3 s
    - {lane: 1, distance_to_stop_line_m: 1.1, speed_mps: 13.0, desired_speed_mps: 13.0}
    - {lane: 1, distance_to_stop_line_m: 31.0, speed_mps: 13.0, desired_speed_mps: 14.49}
    - {lane: 1, distance_to_stop_line_m: 60.9, speed_mps: 13.0, desired_speed_mps: 14.49}
    # lane 2 (outer), 13 m/s, headway 2.4 s
    - {lane: 2, distance_to_stop_line_m: 16.11, speed_mps: 13.0, desired_speed_mps: 13.0}
    - {lane: 2, distance_to_stop_line_m: 47.31, speed_mps: 13.0, desired_speed_mps: 14.32}
    # lane 0 (inner, crossed first), 12.5 m/s
    - {lane: 0, distance_to_stop_line_m: 28.55, speed_mps: 12.5, desired_speed_mps: 12.5}
    # "Veh. 418": the last vehicle before the gap (2.3 s behind the one ahead)
    - {lane: 0, distance_to_stop_line_m: 57.3, speed_mps: 12.5, desired_speed_mps: 13.99}
    # "Veh. 419": 3.4 s behind 418, the vehicle a cooperative planner asks to yield
    - {lane: 0, distance_to_stop_line_m: 99.8, speed_mps: 12.5, desired_speed_mps: 13.01}
    # "Veh. 420": 2.3 s behind 419
    - {lane: 0, distance_to_stop_line_m: 128.55, speed_mps: 12.5, desired_speed_mps: 13.99}

ego:
  distance_to_stop_line_m: 25.0  # [m] front bumper before the stop line at t = 0
  speed_mps: 8.0                 # [m/s] initial speed

planner:
  name: gap              # gap-acceptance baseline (critical gap 4.5 s): waits for the platoon
