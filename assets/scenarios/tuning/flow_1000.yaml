# Held-out tuning scenario of the potential-field baseline (docs/potential-field.md): the default
# intersection and ego start with 1000 veh/h oncoming. scripts/tune_pf.py runs it on seeds
# 9001-9020, which no study uses; the study's scenarios and seeds are never used for tuning.
name: pf_tuning_flow_1000
seed: 9001
duration_s: 60.0

traffic:
  flow_rate_vph: 1000.0  # [veh/h] total over the three crossed lanes, split equally

ego:
  distance_to_stop_line_m: 25.0
  speed_mps: 8.0

planner:
  name: pf
