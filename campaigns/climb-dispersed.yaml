# The paper's 500 m climb anywhere in the envelope: start 300-2500 m (target 800-3000 m),
# 38-55 m/s, any heading, wind to 10 m/s from anywhere, turbulence severity 0-3, payload
# -60..+120 kg and a CG shift the controller's model does not know about.
campaign: climb-dispersed
description: "Paper climb (+500 m) dispersed over the envelope, wind, turbulence, loading"
mission: missions/climb-rough.yaml
runs: 200
seed: 1
dispersions:
  - {path: initial.h_m, uniform: [300, 2500]}
  - {path: "legs[0].setpoints.h_m", same_as: initial.h_m, plus: 500}
  - {path: initial.vt_mps, uniform: [38, 55]}
  - {path: "legs[0].setpoints.vt_mps", same_as: initial.vt_mps}
  - {path: initial.psi_deg, uniform: [0, 360]}
  - {path: "legs[0].setpoints.psi_deg", same_as: initial.psi_deg}
  - {path: initial.wind_ned_mps, wind: {speed_mps: [0, 10], from_deg: [0, 360]}}
  - {path: initial.turbulence, turbulence: {severity: [0, 3]}}
  - {path: plant.payload_kg, uniform: [-60, 120]}
  - {path: plant.cg_x_m, normal: {mean: 0, std: 0.03, clip: [-0.13, 0.13]}}
criteria:
  settled: true                    # h within 20 m of the target for 10 s, within 300 s
  max_abs_dev: {vt_mps: 5, psi_deg: 10}
  max_abs: {phi_deg: 30, beta_deg: 5}
  fallbacks: 0
