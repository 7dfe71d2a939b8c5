# tour.yaml in rough air: a steady wind (the air moves toward N -5, E +3 m/s: 5.8 m/s)
# and MIL-spec Dryden turbulence of
# severity 3 (sigma ~1.5 m/s at 1000 m, docs/jsbsim-c172p.md, Wind and turbulence), seeded so every run is the same.
# Same legs, Q weights, bounds and rates as the tour, flown with the controller's
# defaults otherwise (R, typical deviations, the air-data filter, the iteration's
# tolerance: docs/results.md, "Flying the whole envelope") but no bank limit, like the tour's
# heading change; the settle bands are widened to what rough air allows (h 20 m,
# heading and bank 5 deg), since the tour's 3 m band is never held for 10 s in
# severity-3 turbulence.
mission: tour-gusty
description: "The tour in a 5.8 m/s wind and severity-3 turbulence (seed 7)"
configuration: {mixture_gain: 1.0}   # c172x's automatic mixture, the engine the
                                     # published figures were flown with
                                     # (default: best power; docs/propulsion.md)
initial:
  h_m: 1000
  vt_mps: 45
  psi_deg: 0
  wind_ned_mps: [-5, 3, 0]
  turbulence: {severity: 3, seed: 7}
controller: {dt_s: 0.5, hp: 20, hc: 17, max_iter: 3,     # the paper's (docs/design.md)
             bank_limit_deg: 0}
bounds:                                                 # the paper's (docs/design.md)
  inputs: {thtl: [0, 1], de_deg: [-20, 20], da_deg: [-20, 20], dr_deg: [-15, 15]}
  rates: {thtl_per_s: [-0.2, 0.2], de_dps: [-2, 2], da_dps: [-2, 2], dr_dps: [-2, 2]}
  states: {vt_mps: [10, 76], alpha_deg: [-16, 16], beta_deg: [-15, 15], h_m: [0, 4000]}
legs:
  - name: climb
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 0, psi_deg: 0, h_m: 1500}
    q: {vt_mps: 10, beta_deg: 10, phi_deg: 10, psi_deg: 10, h_m: 10}
    end:
      settled: {tolerances: {h_m: 20, vt_mps: 4}, for_s: 10}
      max_s: 240
  - name: heading-change
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: "+90", h_m: 1500}
    q: {vt_mps: 10, beta_deg: 1, psi_deg: 1, h_m: 10}
    end:
      settled: {tolerances: {psi_deg: 5, h_m: 30}, for_s: 10}
      max_s: 120
  - name: coordinated-turn
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 15, h_m: 1500}
    q: {vt_mps: 10, beta_deg: 1, phi_deg: 1, h_m: 10}
    end:   # held 30 s in the band
      settled: {tolerances: {phi_deg: 5, h_m: 30}, for_s: 30}
      max_s: 120
  - name: level-off
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 0, h_m: 1500}
    q: {vt_mps: 10, beta_deg: 10, phi_deg: 10, h_m: 10}
    end:
      settled: {tolerances: {phi_deg: 5, h_m: 30}, for_s: 10}
      max_s: 90
