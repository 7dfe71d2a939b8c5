# A descent the paper does not fly: 1500 m -> 1200 m at 45 m/s, wings level,
# heading 0, with the climb's weights, R, bounds and rates (docs/design.md). At 45 m/s
# the c172p needs the throttle at idle to descend, where the thrust map is flat: the
# case where Table 1's plain iteration cycled between two extreme plans, and which the
# line search (docs/results.md, "Beyond the paper") was measured on:
#   autopilot fly missions/descent.yaml                          (default)
#   autopilot fly missions/descent.yaml --set line_search=false  (the paper's iteration)
mission: descent
description: "Descend 1500 m -> 1200 m at constant speed (not a paper experiment)"
configuration: {mixture_gain: 1.0}   # c172x's automatic mixture, the engine the
                                     # published figures were flown with
                                     # (default: best power; docs/propulsion.md)
initial: {h_m: 1500, vt_mps: 45, psi_deg: 0}
controller: {dt_s: 0.5, hp: 20, hc: 17, max_iter: 3,     # the paper's (docs/design.md)
             tol: 0.01, bank_limit_deg: 0, air_data_gain: 1,  # the paper's
             throttle_floor: false, offset_free: false}       # (MPCSettings.paper)
sensors: ideal        # the truth, as the paper's controller had it
bounds:                                                 # the paper's (docs/design.md)
  inputs: {thtl: [0, 1], de_deg: [-20, 20], da_deg: [-20, 20], dr_deg: [-15, 15]}
  rates: {thtl_per_s: [-0.2, 0.2], de_dps: [-2, 2], da_dps: [-2, 2], dr_dps: [-2, 2]}
  states: {vt_mps: [10, 76], alpha_deg: [-16, 16], beta_deg: [-15, 15], h_m: [0, 4000]}
legs:
  - name: descent
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 0, psi_deg: 0, h_m: 1200}
    q: {vt_mps: 10, beta_deg: 10, phi_deg: 10, psi_deg: 10, h_m: 10}
    r: 0.1
    typical: {vt_mps: 5, h_m: 100}   # the paper's (docs/design.md)
    end:
      duration_s: 200
      settled: {tolerances: {h_m: 3}, for_s: 10}   # measured and reported only
