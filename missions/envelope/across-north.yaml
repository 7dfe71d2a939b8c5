mission: across-north
description: "Heading 300 -> 60 deg across north at 2000 m, 50 m/s, then back 60 -> 270 (left, 150 deg)"
initial: {h_m: 2000, vt_mps: 50, psi_deg: 300}
legs:
  - name: right-across-north
    setpoints: {vt_mps: 50, beta_deg: 0, psi_deg: 60, h_m: 2000}
    end: {duration_s: 70}
  - name: left-across-north
    setpoints: {vt_mps: 50, beta_deg: 0, psi_deg: 270, h_m: 2000}
    end: {duration_s: 70}
