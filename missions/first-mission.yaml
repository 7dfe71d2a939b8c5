# A mission as a newcomer writes it: set points only, no beta_deg; every
# leg flies coordinated (beta held at 0) by default.
mission: first-mission
description: "Climb to 1800 m, turn to heading 270, descend to 1200 m at 50 m/s"
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: climb
    setpoints: {vt_mps: 45, psi_deg: 0, h_m: 1800}
    end: {duration_s: 240}
  - name: turn-west
    setpoints: {vt_mps: 45, psi_deg: 270, h_m: 1800}
    end: {duration_s: 60}
  - name: descend
    setpoints: {vt_mps: 50, psi_deg: 270, h_m: 1200}
    end: {duration_s: 240}
