# expect: legs[0].setpoints.h_m: 1500 is outside the envelope and bounds in force; allowed: 100 to 1200 m
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1500}
    q: {h_m: 10}
    bounds: {states: {h_m: [0, 1200]}}
    end: {duration_s: 10}
