mission: climbing-turn
description: "Climbing turn: 1000 -> 1400 m while turning +150 deg at 42 m/s, then level off"
initial: {h_m: 1000, vt_mps: 42, psi_deg: 10}
legs:
  - name: climbing-turn
    setpoints: {vt_mps: 42, beta_deg: 0, psi_deg: "+150", h_m: 1400}
    end: {duration_s: 160}
