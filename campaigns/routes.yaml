# The 4 km square of missions/routes/square.yaml flown from anywhere near its start:
# the first corner moved +-400 m (the start position relative to the route), any
# heading within 30 deg of the first track, 500-2500 m, 40-50 m/s, a steady wind to
# 10 m/s from any direction and turbulence up to severity 2 with a seed per run.
# Judged by the route judge (the route floors; in wind or turbulence the wind ones).
campaign: routes
description: "The 4 km square from dispersed starts, winds to 10 m/s, turbulence to severity 2"
mission: ../missions/routes/square.yaml
runs: 100
seed: 23
dispersions:
  - {path: "legs[0].goto.north_m", uniform: [-400, 400]}
  - {path: "legs[0].goto.east_m", uniform: [3600, 4400]}
  - {path: initial.psi_deg, uniform: [60, 120]}
  - {path: initial.h_m, uniform: [500, 2500]}
  - {path: "legs[*].setpoints.h_m", same_as: initial.h_m}
  - {path: initial.vt_mps, uniform: [40, 50]}
  - {path: "legs[*].setpoints.vt_mps", same_as: initial.vt_mps}
  - {path: initial.wind_ned_mps, wind: {speed_mps: [0, 10], from_deg: [0, 360]}}
  - {path: initial.turbulence, turbulence: {severity: [0, 2]}}
criteria:
  route: true
  fallbacks: 0
