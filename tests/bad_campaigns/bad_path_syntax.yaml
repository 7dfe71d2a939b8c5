# expect: dispersions[0].path: 'legs[].setpoints.h_m' is not a path; allowed: keys joined by '.', list elements as [i] or [*]
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
dispersions:
  - {path: "legs[].setpoints.h_m", uniform: [300, 3000]}
