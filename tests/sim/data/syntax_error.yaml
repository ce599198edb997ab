name: syntax_error
traffic:
  flow_rate_vph: 900
  idm: {time_headway_s: 1.5
ego:
  speed_mps: 8
