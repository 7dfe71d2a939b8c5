# expect: seed: -1 is out of range; allowed: >= 0
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: -1
