mission: crosswind-heading
description: "90 deg heading change in a 10 m/s wind from 045"
initial: {h_m: 1200, vt_mps: 45, psi_deg: 0, wind_ned_mps: [-7.071, -7.071, 0]}
legs:
  - name: heading-change
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: 90, h_m: 1200}
    end: {duration_s: 70}
