# expect: legs[0].end.max_s: with duration_s the leg lasts exactly duration_s
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {vt_mps: 45, h_m: 1200}
    q: {vt_mps: 10, h_m: 10}
    end: {duration_s: 10, settled: {tolerances: {h_m: 5}, for_s: 5}, max_s: 60}
