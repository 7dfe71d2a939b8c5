# expect: criteria.settle: unknown key; allowed: settled, max_abs_dev, max_abs, fallbacks
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
criteria: {settle: true}
