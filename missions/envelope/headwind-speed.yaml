mission: headwind-speed
description: "Level speed change 45 -> 55 m/s heading into a 10 m/s wind, then a reversal to tailwind"
initial: {h_m: 900, vt_mps: 45, psi_deg: 270, wind_ned_mps: [0, 10, 0]}
legs:
  - name: speed-up
    setpoints: {vt_mps: 55, beta_deg: 0, psi_deg: 270, h_m: 900}
    end: {duration_s: 60}
  - name: reversal
    setpoints: {vt_mps: 55, beta_deg: 0, psi_deg: 90, h_m: 900}
    end: {duration_s: 80}
