# expect: legs[0].q.h_m: -1 is out of range; allowed: >= 0
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1200}
    q: {h_m: -1}
    end: {duration_s: 10}
