# expect: dispersions[1].plus: legs[0].setpoints.psi_deg is not drawn as a number
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
dispersions:
  - {path: "legs[0].setpoints.psi_deg", uniform: [-30, 30], relative: true}
  - {path: initial.psi_deg, same_as: "legs[0].setpoints.psi_deg", plus: 10}
