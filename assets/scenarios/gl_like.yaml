# A left turn on geometry and traffic like INTERACTION's DR_USA_Intersection_GL main-road
# permissive left turn (entry arm E, exit arm S), the realism anchor of docs/real-data.md
# ("Human left turns beside the planners' on comparable geometry"). Every number is a median
# measured on the recorded tracks and the map with the commands there, not copied from the data:
# two oncoming through lanes crossed, 4.21 m wide at the crossing; the turn's path from its start
# to its end 15.4 m long; 335 through vehicles per hour on the opposite arm; oncoming speed at the
# conflict point 10.9 m/s [8.5, 13.1 for 10-90 %]. The median width is chosen, not measured: 4 m
# makes the nominal turn (gap acceptance drives it) 15.8 m from turn start to turn end, measured
# the same way. The drivers are turnlab's defaults, fitted to GL's yields.
name: gl_like
seed: 1
duration_s: 60.0

intersection:
  approach_lanes: 2
  exit_lanes: 2
  lane_width_m: 4.2
  median_width_m: 4.0
  oncoming_lanes: 2
  exit_length_m: 120.0   # room for the run-out

traffic:
  flow_rate_vph: 335.0
  desired_speed_sd_mps: 1.8
  idm:
    desired_speed_mps: 11.0

simulation:
  run_out_m: 110.0       # drive on past D, so the turn ends and the oncoming vehicles reach P
