# A triangle of 5 km sides that climbs and descends between its points: level at
# 1000 m eastbound, climbing to 1300 m on the second side, back down to 1000 m on the
# third; each corner a 120 deg turn flown by (the turn begins R tan(60 deg) = 767 m
# before the corner, R = 443 m).  Calm air, 45 m/s.
mission: climb-descend
description: "A 5 km triangle, 120 deg fly-by turns, climbing to 1300 m and back down"
initial: {h_m: 1000, vt_mps: 45, psi_deg: 90}
legs:
  - name: east-level
    goto: {north_m: 0, east_m: 5000}
    setpoints: {vt_mps: 45, h_m: 1000}
  - name: climb-south-west
    goto: {north_m: -4330.127, east_m: 2500}
    setpoints: {vt_mps: 45, h_m: 1300}
  - name: descend-north-west
    goto: {north_m: 0, east_m: 0}
    setpoints: {vt_mps: 45, h_m: 1000}
  - name: east-again
    goto: {north_m: 0, east_m: 3000}
    setpoints: {vt_mps: 45, h_m: 1000}
