mission: speed-up
description: "Level speed change 45 -> 58 m/s at 1000 m"
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: speed-up
    setpoints: {vt_mps: 58, beta_deg: 0, psi_deg: 0, h_m: 1000}
    end: {duration_s: 80}
