# expect: legs[1].loiter.radius_m: 300 m is under the turn radius at 45 m/s and the 25 deg bank limit in calm air, V^2 / (g tan(phi_max)) = 443 m; allowed: a radius of at least 443 m
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: in
    goto: {north_m: 3000, east_m: 0}
    setpoints: {vt_mps: 45, h_m: 1000}
  - name: orbit
    loiter: {north_m: 3000, east_m: 300, radius_m: 300, direction: right}
    setpoints: {vt_mps: 45, h_m: 1000}
    end: {turns: 2}
