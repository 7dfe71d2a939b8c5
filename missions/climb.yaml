# The paper's first experiment (docs/design.md): climb 1000 m -> 1500 m at 45 m/s,
# wings level, heading 0. Weights, R, typical deviations, bounds, rates and the
# iteration's tolerance are the paper's, written out here where the controller's
# defaults differ (MPCSettings.paper), so the file says exactly what flies.
mission: climb
description: "Paper experiment 1: climb from 1000 m to 1500 m at constant speed"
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
  - name: climb
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 0, psi_deg: 0, h_m: 1500}
    q: {vt_mps: 10, beta_deg: 10, phi_deg: 10, psi_deg: 10, h_m: 10}
    r: 0.1
    typical: {vt_mps: 5, h_m: 100}   # the paper's (docs/design.md)
    end:
      duration_s: 300
      settled: {tolerances: {h_m: 3}, for_s: 10}   # measured and reported only
