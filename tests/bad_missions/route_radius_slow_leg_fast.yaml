# expect: legs[2].loiter.radius_m: 500 m is under the turn radius at 55 m/s
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: fast
    setpoints: {vt_mps: 55, psi_deg: 0, h_m: 1000}
    end: {duration_s: 30}
  - name: in
    goto: {north_m: 5000, east_m: 0}
  - name: orbit
    loiter: {north_m: 5000, east_m: 500, radius_m: 500, direction: right}
    end: {turns: 1}
