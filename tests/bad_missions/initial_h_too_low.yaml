# expect: initial.h_m: 50 is out of range; allowed: from 100 to 6000 m
mission: bad
initial: {h_m: 50, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {vt_mps: 45, h_m: 1200}
    q: {vt_mps: 10, h_m: 10}
    end: {duration_s: 10}
