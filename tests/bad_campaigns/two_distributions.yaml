# expect: dispersions[0]: has uniform, normal; allowed: exactly one of uniform, normal, choice, same_as, wind, turbulence
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
dispersions:
  - {path: initial.h_m, uniform: [300, 3000], normal: {mean: 1000, std: 10}}
