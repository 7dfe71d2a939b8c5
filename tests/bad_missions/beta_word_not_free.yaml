# expect: legs[0].setpoints.beta_deg: is the string 'loose'; allowed: a number in deg, or 'free'
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {vt_mps: 45, beta_deg: loose}
    end: {duration_s: 10}
