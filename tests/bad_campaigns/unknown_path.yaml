# expect: dispersions[0].path: 'initial.h_mm': initial.h_mm is not in the mission and not an optional key
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
dispersions:
  - {path: initial.h_mm, uniform: [300, 3000]}
