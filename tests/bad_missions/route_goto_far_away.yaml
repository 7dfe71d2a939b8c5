# expect: legs[0].goto.north_m: 1e+07 is out of range; allowed: from -500000 to 500000 m (from where the mission starts)
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    goto: {north_m: 1e7, east_m: 0}
    setpoints: {vt_mps: 45, h_m: 1000}
