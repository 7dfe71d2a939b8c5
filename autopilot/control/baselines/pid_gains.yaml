# Gains of the `pid` baseline (autopilot/control/baselines/pid.py), user units in the
# names. WRITTEN BY tools/tune_pid.py -- do not edit by hand; reproduce with
#   python tools/tune_pid.py   (from the repository root, package installed)
# (deterministic: analytic pole gate, seeded Latin-hypercube start, coordinate
# refinement on missions/tuning/pid_tuning.yaml, real JSBSim c172p in the loop).
tool: tools/tune_pid.py
tuning_mission: missions/tuning/pid_tuning.yaml
method: 'analytic gate (closed-loop z-poles on the c172p model, exact ZOH at dT: radius
  < 0.995, alternating radius <= 0.6 at 42, 45, 50 m/s); hand-set start + 64 Latin-hypercube
  samples (seed 8) in log-space over BOUNDS; 3 coordinate sweeps, factor sqrt 2 then
  square-rooted; design limits fixed: hdot_max_mps, phi_max_deg, theta_max_dev_deg'
flights: 93
rejected_by_gate: 34
wall_s: 76.4
cost: 1525.295
cost_terms:
  vt_mps: 206.9227
  beta_deg: 16.8779
  phi_deg: 55.7175
  psi_deg: 152.1738
  h_m: 987.8332
  bank_excess: 0.0
  effort: 57.885
  chatter: 47.8849
  incomplete: 0.0
poles:
  radius: 0.9884
  alternating_radius: 0.5112
gains:
  thtl_per_mps: 0.2255
  thtl_per_m: 0.02629
  hdot_per_h_per_s: 0.1041
  hdot_max_mps: 4.0
  theta_deg_per_hdot_mps: 0.3551
  theta_deg_per_m: 0.351
  theta_max_dev_deg: 12.0
  de_per_theta: 1.041
  de_per_q_dps: 0.03727
  de_turn_deg: 5.388
  phi_per_psi: 1.294
  phi_max_deg: 30.0
  da_per_phi: 0.2487
  da_per_phi_s: 0.01275
  da_per_p_dps: 0.01091
  dr_per_beta: 0.4573
  dr_per_beta_s: 0.03731
  dr_per_r_dps: 0.4827
  rate_filter_tau_s: 0.9436
