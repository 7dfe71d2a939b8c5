# expect: legs[0]: has both goto and loiter; allowed: one of them (a leg flies to a point or circles one)
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    goto: {north_m: 3000, east_m: 0}
    loiter: {north_m: 3000, east_m: 600, radius_m: 600, direction: left}
    setpoints: {vt_mps: 45, h_m: 1000}
    end: {duration_s: 100}
