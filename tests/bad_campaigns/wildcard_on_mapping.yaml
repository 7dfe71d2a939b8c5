# expect: dispersions[0].path: 'initial[*].h_m': initial is a mapping, not a list
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
dispersions:
  - {path: "initial[*].h_m", uniform: [300, 3000]}
