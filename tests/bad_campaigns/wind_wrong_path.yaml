# expect: dispersions[0].path: 'initial.h_m' with wind; allowed: a wind dispersion writes initial.wind_ned_mps
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
dispersions:
  - {path: initial.h_m, wind: {speed_mps: [0, 10], from_deg: [0, 360]}}
