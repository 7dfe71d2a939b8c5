# Tuning mission of the `pid` baseline: flown ONLY by tools/tune_pid.py, never
# one of the compared missions. Different set points from the paper's: start at
# 50 m/s (not 45), climb 300 m (not 500), a 60 deg heading change (not 90), a 20 deg
# bank (not 15), then a descent with a speed change and a -45 deg heading change at
# 42 m/s (the roll loop must not limit-cycle at low speed either). Paper bounds and rates
# (docs/design.md), so the gains are tuned against the same limits the MPC flies with.
# Fixed leg durations, so every candidate gain set is scored over the same windows.
mission: pid-tuning
description: "PID tuning: climb 1000->1300 m at 50 m/s, +60 deg heading, 20 deg bank, descent to 1150 m at 42 m/s, -45 deg heading"
sensors: ideal   # the gains were tuned on the truth
initial: {h_m: 1000, vt_mps: 50, psi_deg: 0}
controller: {dt_s: 0.5}
bounds:                                                 # the paper's (docs/design.md)
  inputs: {thtl: [0, 1], de_deg: [-20, 20], da_deg: [-20, 20], dr_deg: [-15, 15]}
  rates: {thtl_per_s: [-0.2, 0.2], de_dps: [-2, 2], da_dps: [-2, 2], dr_dps: [-2, 2]}
  states: {vt_mps: [10, 76], alpha_deg: [-16, 16], beta_deg: [-15, 15], h_m: [0, 4000]}
legs:
  - name: climb-300
    setpoints: {vt_mps: 50, beta_deg: 0, phi_deg: 0, psi_deg: 0, h_m: 1300}
    q: {vt_mps: 10, beta_deg: 10, phi_deg: 10, psi_deg: 10, h_m: 10}
    end: {duration_s: 150}
  - name: heading-60
    setpoints: {vt_mps: 50, beta_deg: 0, psi_deg: "+60", h_m: 1300}
    q: {vt_mps: 10, beta_deg: 1, psi_deg: 1, h_m: 10}
    end: {duration_s: 60}
  - name: bank-20
    setpoints: {vt_mps: 50, beta_deg: 0, phi_deg: 20, h_m: 1300}
    q: {vt_mps: 10, beta_deg: 1, phi_deg: 1, h_m: 10}
    end: {duration_s: 45}
  - name: descend-slow
    setpoints: {vt_mps: 42, beta_deg: 0, phi_deg: 0, h_m: 1150}
    q: {vt_mps: 10, beta_deg: 10, phi_deg: 10, h_m: 10}
    end: {duration_s: 120}
  - name: heading-minus-45-slow
    setpoints: {vt_mps: 42, beta_deg: 0, psi_deg: "-45", h_m: 1150}
    q: {vt_mps: 10, beta_deg: 1, psi_deg: 1, h_m: 10}
    end: {duration_s: 50}
