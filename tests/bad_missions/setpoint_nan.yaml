# expect: legs[0].setpoints.h_m: nan is not finite; allowed: a number in m
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {vt_mps: 45, h_m: .nan}
    end: {duration_s: 10}
