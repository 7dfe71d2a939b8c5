# A square of 4 km sides in calm air: east, north, west, south at 1000 m and
# 45 m/s, every corner a 90 deg turn flown by (the turn begins R tan(45 deg) = R before
# the corner, R = V^2 / (g tan 25 deg) = 443 m), back to where it started.
mission: square
description: "A 4 km square in calm air at 1000 m, 45 m/s; four 90 deg fly-by turns"
initial: {h_m: 1000, vt_mps: 45, psi_deg: 90}
legs:
  - name: east
    goto: {north_m: 0, east_m: 4000}
    setpoints: {vt_mps: 45, h_m: 1000}
  - name: north
    goto: {north_m: 4000, east_m: 4000}
    setpoints: {vt_mps: 45, h_m: 1000}
  - name: west
    goto: {north_m: 4000, east_m: 0}
    setpoints: {vt_mps: 45, h_m: 1000}
  - name: south
    goto: {north_m: 0, east_m: 0}
    setpoints: {vt_mps: 45, h_m: 1000}
  - name: east-again
    goto: {north_m: 0, east_m: 2500}
    setpoints: {vt_mps: 45, h_m: 1000}
