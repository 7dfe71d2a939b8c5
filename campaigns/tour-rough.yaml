# The tour in rough air (missions/tour-rough.yaml: tour-gusty's climb +500 m, +90 deg
# heading change, 15 deg turn held 30 s, level-off and rough-air settle bands, on the
# controller's defaults with its bank limit) from anywhere in the
# envelope: start 300-2500 m, 38-55 m/s, any heading, wind to 10 m/s, turbulence
# severity 2-4 with a seed per run, payload and CG.
campaign: tour-rough
description: "The tour in rough air, dispersed over the envelope and loading"
mission: missions/tour-rough.yaml
runs: 200
seed: 1
dispersions:
  - {path: initial.h_m, uniform: [300, 2500]}
  - {path: "legs[0].setpoints.h_m", same_as: initial.h_m, plus: 500}
  - {path: "legs[1].setpoints.h_m", same_as: "legs[0].setpoints.h_m"}
  - {path: "legs[2].setpoints.h_m", same_as: "legs[0].setpoints.h_m"}
  - {path: "legs[3].setpoints.h_m", same_as: "legs[0].setpoints.h_m"}
  - {path: initial.vt_mps, uniform: [38, 55]}
  - {path: "legs[*].setpoints.vt_mps", same_as: initial.vt_mps}
  - {path: initial.psi_deg, uniform: [0, 360]}
  - {path: "legs[0].setpoints.psi_deg", same_as: initial.psi_deg}
  - {path: initial.wind_ned_mps, wind: {speed_mps: [0, 10], from_deg: [0, 360]}}
  - {path: initial.turbulence, turbulence: {severity: [2, 4]}}
  - {path: plant.payload_kg, uniform: [-60, 120]}
  - {path: plant.cg_x_m, normal: {mean: 0, std: 0.03, clip: [-0.13, 0.13]}}
criteria:
  settled: true                    # every leg settles in its rough-air band before max_s
  max_abs_dev: {vt_mps: 6}
  max_abs: {phi_deg: 45, beta_deg: 6}
  fallbacks: 0
