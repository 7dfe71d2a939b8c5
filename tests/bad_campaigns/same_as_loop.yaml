# expect: dispersions[0].same_as: loops: initial.h_m -> legs[0].setpoints.h_m -> initial.h_m; allowed: a chain that ends at a drawn value
campaign: bad
mission: ../campaign_data/short-mission.yaml
runs: 4
seed: 1
dispersions:
  - {path: initial.h_m, same_as: "legs[0].setpoints.h_m"}
  - {path: "legs[0].setpoints.h_m", same_as: initial.h_m}
