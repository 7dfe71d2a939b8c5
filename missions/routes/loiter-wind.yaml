# A loiter in an 8 m/s wind: 3 km north to the circle, then three turns
# counter-clockwise around a point 600 m west of the track's end, radius 600 m.  The
# ground speed runs 37..53 m/s around the circle: the bank the circle needs runs from
# 13 to 25.5 deg, the turn radius the 25 deg limit allows at 53 m/s being 610 m.
mission: loiter-wind
description: "Three left turns of a 600 m circle in an 8 m/s wind from the south-west"
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0, wind_ned_mps: [5.66, 5.66, 0]}
legs:
  - name: inbound
    goto: {north_m: 3000, east_m: 0}
    setpoints: {vt_mps: 45, h_m: 1000}
  - name: orbit
    loiter: {north_m: 3000, east_m: -600, radius_m: 600, direction: left}
    setpoints: {vt_mps: 45, h_m: 1000}
    end: {turns: 3}
