# expect: criteria.max_abs_dev.phi_deg: not one of the states a leg of 
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
criteria:
  max_abs_dev: {phi_deg: 5}
