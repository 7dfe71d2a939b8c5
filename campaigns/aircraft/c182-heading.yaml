# A second aircraft's Monte Carlo: the c182's heading change over its own
# envelope (derived: docs/aircraft.md): 300-3000 m, 40-65 m/s, from any heading, a change
# of -150..+150 deg, wind to 10 m/s, turbulence 0-3, payload and CG.
campaign: c182-heading
description: "c182 heading change dispersed over its envelope, wind, turbulence, loading"
mission: ../missions/c182-heading.yaml
runs: 100
seed: 21
dispersions:
  - {path: initial.h_m, uniform: [300, 3000]}
  - {path: "legs[0].setpoints.h_m", same_as: initial.h_m}
  - {path: initial.vt_mps, uniform: [40, 65]}
  - {path: "legs[0].setpoints.vt_mps", same_as: initial.vt_mps}
  - {path: initial.psi_deg, uniform: [0, 360]}
  - {path: "legs[0].setpoints.psi_deg", uniform: [-150, 150], relative: true}
  - {path: initial.wind_ned_mps, wind: {speed_mps: [0, 10], from_deg: [0, 360]}}
  - {path: initial.turbulence, turbulence: {severity: [0, 3]}}
  - {path: plant.payload_kg, uniform: [-60, 120]}
  - {path: plant.cg_x_m, normal: {mean: 0, std: 0.03, clip: [-0.13, 0.13]}}
criteria:
  settled: true                    # heading within 5 deg for 10 s, within 130 s
  max_abs_dev: {h_m: 30, vt_mps: 5}
  max_abs: {phi_deg: 45, beta_deg: 5}
  fallbacks: 0
