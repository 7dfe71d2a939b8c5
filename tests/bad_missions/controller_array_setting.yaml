# expect: controller.u_min: is set per state/input in user units under bounds:
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
controller: {u_min: [0, -20, -20, -15]}
legs:
  - name: a
    setpoints: {vt_mps: 45, h_m: 1200}
    q: {vt_mps: 10, h_m: 10}
    end: {duration_s: 10}
