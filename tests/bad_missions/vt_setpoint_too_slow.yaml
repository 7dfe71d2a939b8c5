# expect: legs[0].setpoints.vt_mps: 20 is outside the envelope and bounds in force; allowed: 32.7 to 73.7 m/s
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {vt_mps: 20}
    q: {vt_mps: 10}
    end: {duration_s: 10}
