# expect: legs[1].goto: (3000, 20) is 20 m from the goto point of legs[0]; allowed: a point at least 100 m from it
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    goto: {north_m: 3000, east_m: 0}
    setpoints: {vt_mps: 45, h_m: 1000}
  - name: b
    goto: {north_m: 3000, east_m: 20}
    setpoints: {vt_mps: 45, h_m: 1000}
