# expect: dispersions[0]: has no distribution; allowed: exactly one of
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
dispersions:
  - {path: initial.h_m}
