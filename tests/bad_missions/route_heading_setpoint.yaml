# expect: legs[0].setpoints.psi_deg: a route leg's path decides it; allowed on a goto or loiter leg: set points of the other states, not phi_deg, psi_deg, xN_m, yE_m
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    goto: {north_m: 3000, east_m: 0}
    setpoints: {vt_mps: 45, psi_deg: 0, h_m: 1000}
