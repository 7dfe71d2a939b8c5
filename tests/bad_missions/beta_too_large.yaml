# expect: legs[0].setpoints.beta_deg: 12 is outside the envelope and bounds in force; allowed: -10 to 10 deg
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {beta_deg: 12}
    q: {beta_deg: 1}
    end: {duration_s: 10}
