# expect: legs[0].setpoints.altitude: unknown key; allowed: vt_mps, alpha_deg
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {altitude: 1500}
    q: {h_m: 10}
    end: {duration_s: 10}
