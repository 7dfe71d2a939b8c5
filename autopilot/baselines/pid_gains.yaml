# Gains of the `pid` baseline (autopilot/baselines/pid.py), user units in the
# names. WRITTEN BY tools/tune_pid.py -- do not edit by hand; reproduce with
#   /work/venv/bin/python tools/tune_pid.py
# (deterministic: coordinate search in log-space on
# missions/tuning/pid_tuning.yaml, real JSBSim c172p in the loop).
tool: tools/tune_pid.py
tuning_mission: missions/tuning/pid_tuning.yaml
method: 'coordinate search in log-space, 5 sweeps, factor 2 then square-rooted each
  sweep; design limits fixed: hdot_max_mps, phi_max_deg, theta_max_dev_deg'
evaluations: 142
wall_s: 68.7
cost: 2382.5553
cost_terms:
  vt_mps: 254.6913
  beta_deg: 17.0936
  phi_deg: 52.3257
  psi_deg: 158.2326
  h_m: 1107.5464
  bank_excess: 11.3316
  effort: 781.3342
  incomplete: 0.0
gains:
  thtl_per_mps: 0.07071
  thtl_per_m: 0.01
  hdot_per_h_per_s: 0.2089
  hdot_max_mps: 4.0
  theta_deg_per_hdot_mps: 1.2
  theta_deg_per_m: 0.2
  theta_max_dev_deg: 12.0
  de_per_theta: 4.0
  de_per_q_dps: 1.0
  de_turn_deg: 5.0
  phi_per_psi: 1.0
  phi_max_deg: 30.0
  da_per_phi: 0.5
  da_per_phi_s: 0.05
  da_per_p_dps: 0.2751
  dr_per_beta: 1.0
  dr_per_beta_s: 0.1
  dr_per_r_dps: 0.2847
