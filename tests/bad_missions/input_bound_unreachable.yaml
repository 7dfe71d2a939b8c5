# expect: legs[0].bounds.inputs.de_deg: [30, 40] lies outside what the aircraft can do
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1200}
    q: {h_m: 10}
    bounds: {inputs: {de_deg: [30, 40]}}
    end: {duration_s: 10}
