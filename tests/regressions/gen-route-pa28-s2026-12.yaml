# explore: failed: fly_away
# fly_away (leg 2): 3933 m from the track's segment (limit 4 turn radii 2105 m + 200)
mission: gen-route-pa28-s2026-12
description: generated (route, seed 2026, index 12)
aircraft: pa28
sensors: realistic
initial:
  h_m: 903.0
  vt_mps: 42.3
  psi_deg: 283.7
  wind_ned_mps: [-5.7, -3.63, 0.0]
legs:
- name: wp1
  goto: {north_m: -499.7, east_m: -362.3}
  setpoints: {vt_mps: 42.3, h_m: 903.0}
- name: wp2
  goto: {north_m: -4773.1, east_m: 154.5}
- name: wp3
  goto: {north_m: -2349.4, east_m: 351.4}
- name: wp4
  goto: {north_m: -1546.0, east_m: -1028.1}
  setpoints: {h_m: 687.0}
- name: orbit
  loiter: {north_m: -1546.0, east_m: -1028.1, radius_m: 903.0, direction: right}
  end: {duration_s: 350.0}
