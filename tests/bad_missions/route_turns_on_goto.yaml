# expect: legs[0].end.turns: only a loiter leg counts turns; allowed on a goto leg: duration_s, settled, max_s
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    goto: {north_m: 3000, east_m: 0}
    setpoints: {vt_mps: 45, h_m: 1000}
    end: {turns: 2}
