# explore: failed: fly_away, loiter_captured
# fly_away (leg 3): 5471 m from the centre (limit D + 4R = 1142 + 3516)
# loiter_captured (leg 3): circling the wrong way or not at all from 233 s (swept 60 deg the asked way, expected ~351)
mission: gen-route-pa28-s2026-52
description: generated (route, seed 2026, index 52)
aircraft: pa28
sensors: realistic
initial:
  h_m: 300.0
  vt_mps: 44.1
  psi_deg: 230.2
  wind_ned_mps: [-9.16, 1.69, 0.0]
legs:
- name: wp1
  goto: {north_m: 477.6, east_m: 126.9}
  setpoints: {vt_mps: 44.1, h_m: 300.0}
- name: wp2
  goto: {north_m: 794.6, east_m: 712.0}
  setpoints: {h_m: 456.0}
- name: wp3
  goto: {north_m: 1371.7, east_m: 827.2}
- name: orbit
  loiter: {north_m: 263.6, east_m: 587.0, radius_m: 879.0, direction: left}
  end: {duration_s: 389.0}
