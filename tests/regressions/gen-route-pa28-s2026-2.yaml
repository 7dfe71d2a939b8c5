# explore: failed: loiter_captured
# loiter_captured (leg 2): within 701.9 m of the circle from 209 s (limit 25 m)
mission: gen-route-pa28-s2026-2
description: generated (route, seed 2026, index 2)
aircraft: pa28
sensors: realistic
initial:
  h_m: 775.0
  vt_mps: 41.8
  psi_deg: 198.7
  wind_ned_mps: [0.24, 0.07, 0.0]
legs:
- name: wp1
  goto: {north_m: -734.7, east_m: 510.1}
  setpoints: {vt_mps: 41.8, h_m: 775.0}
- name: wp2
  goto: {north_m: -3239.2, east_m: -1167.5}
- name: orbit
  loiter: {north_m: -4054.6, east_m: -1254.3, radius_m: 820.0, direction: right}
  end: {duration_s: 348.0}
