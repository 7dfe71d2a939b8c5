# expect: dispersion: unknown key; allowed: campaign, mission, runs, seed, description, aircraft, dispersions, criteria
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
dispersion: []
