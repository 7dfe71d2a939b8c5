# expect: bounds.rates.de_dps: min 2 > max -2
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
bounds: {rates: {de_dps: [2, -2]}}
legs:
  - name: a
    setpoints: {vt_mps: 45, h_m: 1200}
    q: {vt_mps: 10, h_m: 10}
    end: {duration_s: 10}
