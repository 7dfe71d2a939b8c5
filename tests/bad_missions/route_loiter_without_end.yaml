# expect: legs[0].end: missing; a loiter leg needs end: with duration_s or turns
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: orbit
    loiter: {north_m: 2000, east_m: 0, radius_m: 600, direction: left}
    setpoints: {vt_mps: 45, h_m: 1000}
