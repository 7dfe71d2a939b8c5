# expect: dispersions[0].choice: is a list; allowed: a non-empty list of values
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
dispersions:
  - {path: controller.hp, choice: []}
