mission: turn-30
description: "Coordinated turn at 30 deg bank, 55 m/s, 1500 m; then wings level"
initial: {h_m: 1500, vt_mps: 55, psi_deg: 0}
legs:
  - name: turn
    setpoints: {vt_mps: 55, beta_deg: 0, phi_deg: 30, h_m: 1500}
    end: {duration_s: 60}
  - name: roll-out
    setpoints: {vt_mps: 55, beta_deg: 0, phi_deg: 0, h_m: 1500}
    end: {duration_s: 30}
