# expect: legs[0].setpoints.h_m: is the string 'high'; allowed: a number in m
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: high}
    q: {h_m: 10}
    end: {duration_s: 10}
