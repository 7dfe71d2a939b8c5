# The paper's third experiment (docs/design.md): coordinated turn at 15 deg bank
# holding 1000 m and 45 m/s; 150 s is more than one full circle (about 100 s at
# 45 m/s and 15 deg). Paper weights, R, bounds and rates.
mission: turn
description: "Paper experiment 3: coordinated 15 deg bank turn at constant altitude and speed"
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
configuration: {mixture_gain: 1.0}   # c172x's automatic mixture, the engine the
                                     # published figures were flown with
                                     # (default: best power; docs/propulsion.md)
controller: {dt_s: 0.5, hp: 20, hc: 17, max_iter: 3,     # the paper's (docs/design.md)
             tol: 0.01, bank_limit_deg: 0, air_data_gain: 1,  # the paper's
             throttle_floor: false, offset_free: false}       # (MPCSettings.paper)
sensors: ideal        # the truth, as the paper's controller had it
bounds:                                                 # the paper's (docs/design.md)
  inputs: {thtl: [0, 1], de_deg: [-20, 20], da_deg: [-20, 20], dr_deg: [-15, 15]}
  rates: {thtl_per_s: [-0.2, 0.2], de_dps: [-2, 2], da_dps: [-2, 2], dr_dps: [-2, 2]}
  states: {vt_mps: [10, 76], alpha_deg: [-16, 16], beta_deg: [-15, 15], h_m: [0, 4000]}
legs:
  - name: coordinated-turn
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 15, h_m: 1000}
    q: {vt_mps: 10, beta_deg: 1, phi_deg: 1, h_m: 10}
    r: 0.1
    typical: {vt_mps: 5, h_m: 100}   # the paper's (docs/design.md)
    end:
      duration_s: 150
      settled: {tolerances: {phi_deg: 1}, for_s: 10}   # measured and reported only
