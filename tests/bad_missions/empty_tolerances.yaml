# expect: legs[0].end.settled.tolerances: is empty; allowed: tolerances for states
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {vt_mps: 45, h_m: 1200}
    q: {vt_mps: 10, h_m: 10}
    end: {settled: {tolerances: {}, for_s: 5}, max_s: 60}
