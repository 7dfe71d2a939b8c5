# expect: line 5, column 5: YAML error
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: [4
seed: 1
dispersions: []
