mission: heading-high
description: "90 deg heading change at 3000 m, 45 m/s"
initial: {h_m: 3000, vt_mps: 45, psi_deg: 0}
legs:
  - name: heading-change
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: 90, h_m: 3000}
    end: {duration_s: 70}
