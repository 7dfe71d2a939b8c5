# expect: dispersions[0].uniform: min 3000 > max 300; allowed: [min, max] with min <= max
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
dispersions:
  - {path: initial.h_m, uniform: [3000, 300]}
