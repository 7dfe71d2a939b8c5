# expect: legs[0].end.max_s: missing; a leg that ends when settled needs max_s
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1200}
    q: {h_m: 10}
    end:
      settled: {tolerances: {h_m: 3}, for_s: 10}
