# expect: dispersions[0].normal.std: -1 is out of range; allowed: >= 0
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
dispersions:
  - {path: plant.cg_x_m, normal: {mean: 0, std: -1}}
