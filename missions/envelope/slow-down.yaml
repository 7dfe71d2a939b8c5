mission: slow-down
description: "Level speed change 58 -> 38 m/s at 1500 m"
initial: {h_m: 1500, vt_mps: 58, psi_deg: 0}
legs:
  - name: slow-down
    setpoints: {vt_mps: 38, beta_deg: 0, psi_deg: 0, h_m: 1500}
    end: {duration_s: 80}
