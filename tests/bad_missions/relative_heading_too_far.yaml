# expect: legs[0].setpoints.psi_deg: 270 deg relative is out of range
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {psi_deg: "+270"}
    q: {psi_deg: 1}
    end: {duration_s: 10}
