mission: high-slow-down
description: "Level speed change 50 -> 40 m/s at 3400 m, then a 60 deg heading change"
initial: {h_m: 3400, vt_mps: 50, psi_deg: 0}
legs:
  - name: slow-down
    setpoints: {vt_mps: 40, beta_deg: 0, psi_deg: 0, h_m: 3400}
    end: {duration_s: 60}
  - name: heading-change
    setpoints: {vt_mps: 40, beta_deg: 0, psi_deg: 60, h_m: 3400}
    end: {duration_s: 50}
