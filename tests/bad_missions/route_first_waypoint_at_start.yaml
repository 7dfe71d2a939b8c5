# expect: legs[0].goto: (0, 0) is 0 m from where the mission starts; allowed: a point at least 100 m from it
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    goto: {north_m: 0, east_m: 0}
    setpoints: {vt_mps: 45, h_m: 1000}
