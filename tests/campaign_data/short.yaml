# The campaign the tests fly: 12 runs of a 40 s heading change, dispersed everywhere.
campaign: short
mission: short-mission.yaml
runs: 12
seed: 3
dispersions:
  - {path: initial.h_m, uniform: [600, 2000]}
  - {path: initial.vt_mps, uniform: [40, 50]}
  - {path: "legs[*].setpoints.vt_mps", same_as: initial.vt_mps}
  - {path: "legs[*].setpoints.h_m", same_as: initial.h_m}
  - {path: initial.psi_deg, uniform: [0, 360]}
  - {path: "legs[0].setpoints.psi_deg", uniform: [-60, 60], relative: true}
  - {path: initial.wind_ned_mps, wind: {speed_mps: [0, 6], from_deg: [0, 360]}}
  - {path: initial.turbulence, turbulence: {severity: [0, 2]}}
  - {path: plant.payload_kg, uniform: [-60, 120]}
  - {path: plant.cg_x_m, normal: {mean: 0, std: 0.03, clip: [-0.1, 0.1]}}
criteria:
  settled: true
  max_abs_dev: {h_m: 15}
  max_abs: {phi_deg: 20, beta_deg: 5}   # the default 25 deg bank limit: the larger changes fail
  fallbacks: 0
