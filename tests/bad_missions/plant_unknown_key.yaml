# expect: plant.cg_y_m: unknown key; allowed: payload_kg, cg_x_m
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
plant: {cg_y_m: 0.1}
legs:
  - name: a
    setpoints: {h_m: 1000}
    q: {h_m: 10}
    end: {duration_s: 10}
