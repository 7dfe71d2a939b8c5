# The paper's climb (missions/climb.yaml), flown with one extension: the prediction
# model carries the engine's response to throttle as a 13th state, a first-order lag
# of 1.3 s measured on the c172p (autopilot/model/engine_lag.py). Everything else is
# the paper's. It removes the lightly damped airspeed/throttle oscillation after the
# level-off that the 12-state model leaves (README, "Beyond the paper").
mission: climb-engine-lag
description: "Paper experiment 1 with a 13th model state for the engine's throttle lag (tau 1.3 s)"
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
controller: {engine_lag_s: 1.3, dt_s: 0.5, hp: 20, hc: 17, max_iter: 3}   # SPEC section 6
bounds:                                                 # SPEC section 6
  inputs: {thtl: [0, 1], de_deg: [-20, 20], da_deg: [-20, 20], dr_deg: [-15, 15]}
  rates: {thtl_per_s: [-0.2, 0.2], de_dps: [-2, 2], da_dps: [-2, 2], dr_dps: [-2, 2]}
  states: {vt_mps: [10, 76], alpha_deg: [-16, 16], beta_deg: [-15, 15], h_m: [0, 4000]}
legs:
  - name: climb
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 0, psi_deg: 0, h_m: 1500}
    q: {vt_mps: 10, beta_deg: 10, phi_deg: 10, psi_deg: 10, h_m: 10}
    r: 0.1
    end:
      duration_s: 300
      settled: {tolerances: {h_m: 3}, for_s: 10}   # measured and reported only
