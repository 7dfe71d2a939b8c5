# expect: legs[0].setpoints.phi_deg: 60 is outside the envelope and bounds in force; allowed: -45 to 45 deg
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {phi_deg: 60}
    q: {phi_deg: 1}
    end: {duration_s: 10}
