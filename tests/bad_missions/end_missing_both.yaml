# expect: legs[0].end: has neither duration_s nor settled
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1200}
    q: {h_m: 10}
    end: {}
