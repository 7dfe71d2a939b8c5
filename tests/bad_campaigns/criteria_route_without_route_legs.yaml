# expect: criteria.route: no leg of
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
criteria:
  route: true
