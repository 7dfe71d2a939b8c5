# expect: dispersions[0].path: 'legs[3].setpoints.h_m': legs[3] does not exist: legs has 1 element(s)
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
dispersions:
  - {path: "legs[3].setpoints.h_m", uniform: [300, 3000]}
