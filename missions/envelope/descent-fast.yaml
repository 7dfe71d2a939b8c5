mission: descent-fast
description: "Descent 3200 -> 900 m at 55 m/s"
initial: {h_m: 3200, vt_mps: 55, psi_deg: 200}
legs:
  - name: descent
    setpoints: {vt_mps: 55, beta_deg: 0, psi_deg: 200, h_m: 900}
    end: {duration_s: 400}
