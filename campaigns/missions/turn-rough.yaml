# The paper's coordinated turn (missions/turn.yaml: the paper's set points, weights,
# bounds, rates) as a campaign's base: the settle band widened for rough air (bank
# within 5 deg for 10 s, as missions/tour-gusty.yaml). The campaign sets the direction.
mission: turn-rough
description: "Paper experiment 3 (15 deg coordinated turn), settle band for rough air"
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
controller: {dt_s: 0.5, hp: 20, hc: 17, max_iter: 3}   # the paper's (docs/design.md)
bounds:                                                 # the paper's (docs/design.md)
  inputs: {thtl: [0, 1], de_deg: [-20, 20], da_deg: [-20, 20], dr_deg: [-15, 15]}
  rates: {thtl_per_s: [-0.2, 0.2], de_dps: [-2, 2], da_dps: [-2, 2], dr_dps: [-2, 2]}
  states: {vt_mps: [10, 76], alpha_deg: [-16, 16], beta_deg: [-15, 15], h_m: [0, 4000]}
legs:
  - name: coordinated-turn
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 15, h_m: 1000}
    q: {vt_mps: 10, beta_deg: 1, phi_deg: 1, h_m: 10}
    r: 0.1
    end:
      duration_s: 150
      settled: {tolerances: {phi_deg: 5}, for_s: 10}   # measured, judged by the campaign
