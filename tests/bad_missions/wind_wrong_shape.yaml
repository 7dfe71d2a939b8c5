# expect: initial.wind_ned_mps: is a list; allowed: a list [north, east, down] in m/s
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0, wind_ned_mps: [1, 2]}
legs:
  - name: a
    setpoints: {vt_mps: 45, h_m: 1200}
    q: {vt_mps: 10, h_m: 10}
    end: {duration_s: 10}
