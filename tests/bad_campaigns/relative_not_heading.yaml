# expect: dispersions[0].relative: 'initial.h_m' is not a heading set point; allowed: relative: true on legs[..].setpoints.psi_deg
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
dispersions:
  - {path: initial.h_m, uniform: [300, 3000], relative: true}
