# expect: dispersions[0].same_as: 'initial.vt_mps' is not the path of a dispersion; allowed: one of legs[*].setpoints.vt_mps
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
dispersions:
  - {path: "legs[*].setpoints.vt_mps", same_as: initial.vt_mps}
