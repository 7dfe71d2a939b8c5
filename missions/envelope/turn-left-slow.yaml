mission: turn-left-slow
description: "Coordinated left turn at 20 deg bank, 38 m/s, 600 m"
initial: {h_m: 600, vt_mps: 38, psi_deg: 90}
legs:
  - name: turn
    setpoints: {vt_mps: 38, beta_deg: 0, phi_deg: -20, h_m: 600}
    end: {duration_s: 90}
