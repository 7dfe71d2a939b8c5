# A 40 s heading change for the campaign tests (short flights: the tests fly it often).
mission: short-heading
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
controller: {dt_s: 0.5, hp: 20, hc: 17, max_iter: 3}   # the paper's
legs:
  - name: turn
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: "+30", h_m: 1000}
    q: {vt_mps: 10, beta_deg: 1, psi_deg: 1, h_m: 10}
    end:
      duration_s: 40
      settled: {tolerances: {psi_deg: 2}, for_s: 5}
