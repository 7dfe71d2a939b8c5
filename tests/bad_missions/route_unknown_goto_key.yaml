# expect: legs[0].goto.alt_m: unknown key; allowed: north_m, east_m
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    goto: {north_m: 3000, east_m: 0, alt_m: 1200}
    setpoints: {vt_mps: 45, h_m: 1000}
