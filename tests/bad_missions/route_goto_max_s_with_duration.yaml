# expect: legs[0].end.max_s: with duration_s the leg lasts at most duration_s; allowed: one of duration_s and max_s
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    goto: {north_m: 3000, east_m: 0}
    setpoints: {vt_mps: 45, h_m: 1000}
    end: {duration_s: 100, max_s: 200}
