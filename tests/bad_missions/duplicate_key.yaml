# expect: duplicate key 'h_m'
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1200, h_m: 1300}
    q: {h_m: 10}
    end: {duration_s: 10}
