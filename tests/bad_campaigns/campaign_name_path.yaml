# expect: campaign: '../x' has characters a directory name should not have
campaign: ../x
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
