name: unknown_nested_key
traffic:
  flow_rate_vph: 900
  idm:
    desired_speed_mps: 13.9
    tau: 1.2
