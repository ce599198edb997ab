# icmp, pf and gap on GL-like geometry and traffic (assets/scenarios/gl_like.yaml), their left
# turns measured with the recorded ones' definitions (docs/real-data.md):
#   turnlab study assets/studies/gl_like.yaml --jobs 2 --keep-logs --no-figures --out OUT
#   turnlab data import --tracks OUT/runs/*-icmp/tracks.csv --map empty.osm --out OUT/import/icmp
name: gl_like
scenario: gl_like
planners: [icmp, pf, gap]
seed: 2028
scenarios: 40
draw:
  traffic.flow_rate_vph: [227, 443]   # GL's opposite through flow per file, 10-90 %
