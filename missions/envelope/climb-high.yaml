mission: climb-high
description: "Climb 1500 -> 2600 m at 40 m/s"
initial: {h_m: 1500, vt_mps: 40, psi_deg: 120}
legs:
  - name: climb
    setpoints: {vt_mps: 40, beta_deg: 0, psi_deg: 120, h_m: 2600}
    end: {duration_s: 420}
