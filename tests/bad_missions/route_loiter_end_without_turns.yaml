# expect: legs[0].end: has neither duration_s nor turns; allowed: duration_s and/or turns
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: orbit
    loiter: {north_m: 2000, east_m: 0, radius_m: 600, direction: left}
    setpoints: {vt_mps: 45, h_m: 1000}
    end: {max_s: 300}
