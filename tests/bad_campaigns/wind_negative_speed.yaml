# expect: dispersions[0].wind.speed_mps: -2 m/s; allowed: speeds >= 0
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
dispersions:
  - {path: initial.wind_ned_mps, wind: {speed_mps: [-2, 10], from_deg: [0, 360]}}
