# expect: dispersions[0] (legs[0].setpoints.psi_deg): run 0 draws 200, which makes the mission invalid: 
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
dispersions:
  - {path: "legs[0].setpoints.psi_deg", uniform: [200, 200], relative: true}
