mission: gusty-changes
description: "Severity-3 turbulence and a 6 m/s wind: a speed change, then a 120 deg heading change"
initial: {h_m: 1500, vt_mps: 45, psi_deg: 0, wind_ned_mps: [3, -5, 0], turbulence: {severity: 3, seed: 11}}
legs:
  - name: speed-up
    setpoints: {vt_mps: 52, beta_deg: 0, psi_deg: 0, h_m: 1500}
    end: {duration_s: 60}
  - name: heading-change
    setpoints: {vt_mps: 52, beta_deg: 0, psi_deg: 120, h_m: 1500}
    end: {duration_s: 70}
