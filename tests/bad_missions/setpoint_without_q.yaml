# expect: legs[0].q.h_m: missing; every set point needs a Q weight
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {vt_mps: 45, h_m: 1200}
    q: {vt_mps: 10}
    end: {duration_s: 10}
