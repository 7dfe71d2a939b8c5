# expect: legs[0].goto.east_m: missing; this key is required
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    goto: {north_m: 3000}
    setpoints: {vt_mps: 45, h_m: 1000}
