# expect: dispersions[0] (controller.hp): run 0 draws 'twenty', which makes the mission invalid: 
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
dispersions:
  - {path: controller.hp, choice: [twenty]}
