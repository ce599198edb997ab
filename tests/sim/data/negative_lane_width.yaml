# a lane narrower than any road allows
name: negative_lane_width
intersection:
  approach_lanes: 3
  lane_width_m: -3.5   # [m]
