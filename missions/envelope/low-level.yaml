mission: low-level
description: "Low level at 150 m: speed change 40 -> 50 m/s and a 90 deg heading change"
initial: {h_m: 150, vt_mps: 40, psi_deg: 180}
legs:
  - name: speed-up
    setpoints: {vt_mps: 50, beta_deg: 0, psi_deg: 180, h_m: 150}
    end: {duration_s: 50}
  - name: heading-change
    setpoints: {vt_mps: 50, beta_deg: 0, psi_deg: 270, h_m: 150}
    end: {duration_s: 50}
