# expect: initial.vt_mps: is the boolean true; allowed: a number from 32.7 to 73.7 m/s
mission: bad
initial: {h_m: 1000, vt_mps: yes, psi_deg: 0}
legs:
  - name: a
    setpoints: {vt_mps: 45, h_m: 1200}
    q: {vt_mps: 10, h_m: 10}
    end: {duration_s: 10}
