# Route legs mixed with set-point legs, in a 5 m/s wind from the west: a climb on a
# heading, a goto from wherever the climb ended (its track starts there), a second
# goto after a 90 deg fly-by turn at 50 m/s, a heading change to the south and a
# slow-down as set points, a loiter joined on its east side (1.25 turns, leaving it
# heading west) and a goto home, descending.
mission: mixed
description: "Set-point legs and route legs in one mission, 5 m/s wind from the west"
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0, wind_ned_mps: [0, 5, 0]}
legs:
  - name: climb
    setpoints: {vt_mps: 45, psi_deg: 0, h_m: 1200}
    end: {duration_s: 60}
  - name: to-a
    goto: {north_m: 6000, east_m: 600}
    setpoints: {vt_mps: 45, h_m: 1200}
  - name: to-b
    goto: {north_m: 6000, east_m: 5000}
    setpoints: {vt_mps: 50, h_m: 1200}
  - name: heading-south
    setpoints: {vt_mps: 50, psi_deg: 180, h_m: 1200}
    end: {duration_s: 60}
  - name: slow-down
    setpoints: {vt_mps: 42, psi_deg: 180, h_m: 1200}
    end: {duration_s: 40}
  - name: orbit
    loiter: {north_m: 1800, east_m: 5600, radius_m: 600, direction: right}
    setpoints: {vt_mps: 42, h_m: 1200}
    end: {turns: 1.25}
  - name: home
    goto: {north_m: 1000, east_m: -1000}
    setpoints: {vt_mps: 45, h_m: 1000}
