# missions/tour-gusty.yaml as a campaign's base, on the controller's defaults with the
# default bank limit on (25 deg; tour-gusty switches it off to compare with the paper's
# tour): the heading leg's bank is what the rough-air tour campaign judges.  Same legs,
# Q weights, bounds, rates and rough-air settle bands; the campaign sets the wind, the
# turbulence, the start and the loading.
mission: tour-rough
description: "The tour in rough air on the controller's defaults (bank limit on)"
initial:
  h_m: 1000
  vt_mps: 45
  psi_deg: 0
  wind_ned_mps: [-5, 3, 0]
  turbulence: {severity: 3, seed: 7}
controller: {dt_s: 0.5, hp: 20, hc: 17, max_iter: 3}   # the paper's (docs/design.md)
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
