# The three paper maneuvers chained, each leg ending when it has settled: climb to
# 1500 m, a 90 deg heading change (relative to the heading when the leg starts), a
# coordinated 15 deg turn, and a level-off back to wings level. Weights are the
# paper's for each maneuver (docs/design.md); R = 0.1, paper bounds and rates.
mission: tour
description: "Climb, 90 deg heading change, coordinated turn and level-off, switching on settled"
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
      settled: {tolerances: {h_m: 3, vt_mps: 1.5}, for_s: 10}
      max_s: 240
  - name: heading-change
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: "+90", h_m: 1500}
    q: {vt_mps: 10, beta_deg: 1, psi_deg: 1, h_m: 10}
    r: 0.1
    typical: {vt_mps: 5, h_m: 100}   # the paper's (docs/design.md)
    end:
      settled: {tolerances: {psi_deg: 1, h_m: 10}, for_s: 10}
      max_s: 120
  - name: coordinated-turn
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 15, h_m: 1500}
    q: {vt_mps: 10, beta_deg: 1, phi_deg: 1, h_m: 10}
    r: 0.1
    typical: {vt_mps: 5, h_m: 100}   # the paper's (docs/design.md)
    end:   # held 30 s in the band: about a quarter circle at 15 deg bank
      settled: {tolerances: {phi_deg: 1, h_m: 3}, for_s: 30}
      max_s: 120
  - name: level-off
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 0, h_m: 1500}
    q: {vt_mps: 10, beta_deg: 10, phi_deg: 10, h_m: 10}
    r: 0.1
    typical: {vt_mps: 5, h_m: 100}   # the paper's (docs/design.md)
    end:
      settled: {tolerances: {phi_deg: 1, h_m: 3}, for_s: 10}
      max_s: 90
