# expect: bad_campaigns/no-such-mission.yaml: no such file; allowed: a mission YAML file
campaign: bad
mission: no-such-mission.yaml
runs: 4
seed: 1
