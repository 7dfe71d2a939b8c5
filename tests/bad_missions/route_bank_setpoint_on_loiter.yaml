# expect: legs[0].setpoints.phi_deg: a route leg's path decides it
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: orbit
    loiter: {north_m: 2000, east_m: 0, radius_m: 600, direction: left}
    setpoints: {vt_mps: 45, phi_deg: 20, h_m: 1000}
    end: {duration_s: 200}
