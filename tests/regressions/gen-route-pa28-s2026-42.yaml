# explore: failed: loiter_captured
# loiter_captured (leg 2): within 1454.4 m of the circle from 293 s (limit 25 m)
mission: gen-route-pa28-s2026-42
description: generated (route, seed 2026, index 42)
aircraft: pa28
sensors: realistic
initial:
  h_m: 579.0
  vt_mps: 40.9
  psi_deg: 199.3
  wind_ned_mps: [-10.31, 6.74, 0.0]
legs:
- name: wp1
  goto: {north_m: 206.4, east_m: 559.4}
  setpoints: {vt_mps: 40.9, h_m: 579.0}
- name: wp2
  goto: {north_m: 5429.5, east_m: 353.1}
  setpoints: {h_m: 680.0}
- name: orbit
  loiter: {north_m: 5816.5, east_m: 1524.8, radius_m: 1234.0, direction: right}
  end: {duration_s: 443.0}
