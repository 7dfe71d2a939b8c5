# expect: legs[0].loiter.direction: is the string 'clockwise'; allowed: left (counter-clockwise seen from above, north up) or right (clockwise)
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: orbit
    loiter: {north_m: 2000, east_m: 0, radius_m: 600, direction: clockwise}
    setpoints: {vt_mps: 45, h_m: 1000}
    end: {duration_s: 200}
