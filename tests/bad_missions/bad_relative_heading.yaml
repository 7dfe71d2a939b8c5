# expect: legs[0].setpoints.psi_deg: 'left a bit' is not a heading
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {psi_deg: left a bit}
    q: {psi_deg: 1}
    end: {duration_s: 10}
