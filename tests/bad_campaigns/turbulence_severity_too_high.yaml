# expect: dispersions[0].turbulence.severity[1]: 9 is out of range; allowed: from 0 to 7
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
dispersions:
  - {path: initial.turbulence, turbulence: {severity: [0, 9]}}
