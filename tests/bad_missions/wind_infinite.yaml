# expect: initial.wind_ned_mps[0]: inf is not finite; allowed: a number from -30 to 30 m/s
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0, wind_ned_mps: [.inf, 0, 0]}
legs:
  - name: a
    setpoints: {vt_mps: 45, h_m: 1000}
    end: {duration_s: 10}
