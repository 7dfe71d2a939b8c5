# expect: dispersions[0].plus: with uniform; allowed: plus only with same_as
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
dispersions:
  - {path: initial.h_m, uniform: [300, 3000], plus: 500}
