mission: heading-low-slow
description: "-120 deg heading change at 300 m, 36 m/s"
initial: {h_m: 300, vt_mps: 36, psi_deg: 45}
legs:
  - name: left-turn
    setpoints: {vt_mps: 36, beta_deg: 0, psi_deg: "-120", h_m: 300}
    end: {duration_s: 70}
