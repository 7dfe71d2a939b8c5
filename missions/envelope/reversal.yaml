mission: reversal
description: "180 deg heading reversal at 1000 m, 45 m/s"
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: reversal
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: "+180", h_m: 1000}
    end: {duration_s: 90}
