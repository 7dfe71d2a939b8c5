# expect: dispersions[0] (initial.h_m): run 0 draws 50, which makes the mission invalid: 
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
dispersions:
  - {path: initial.h_m, uniform: [50, 50]}
