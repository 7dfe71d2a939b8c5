# expect: dispersions[1].path: legs[0].setpoints.h_m is also written by dispersions[0] (legs[*].setpoints.h_m); allowed: one dispersion per value
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
dispersions:
  - {path: "legs[*].setpoints.h_m", uniform: [300, 3000]}
  - {path: "legs[0].setpoints.h_m", uniform: [300, 3000]}
