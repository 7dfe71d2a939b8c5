# Gains of the `pid` baseline (autopilot/baselines/pid.py), user units in the
# names. WRITTEN BY tools/tune_pid.py -- do not edit by hand; reproduce with
#   /work/venv/bin/python tools/tune_pid.py
# (deterministic: coordinate search in log-space on
# missions/tuning/pid_tuning.yaml, real JSBSim c172p in the loop).
tool: tools/tune_pid.py
tuning_mission: missions/tuning/pid_tuning.yaml
method: 'coordinate search in log-space, 5 sweeps, factor 2 then square-rooted each
  sweep; design limits fixed: hdot_max_mps, phi_max_deg, theta_max_dev_deg'
evaluations: 135
wall_s: 64.9
cost: 1752.5862
cost_terms:
  vt_mps: 187.3315
  beta_deg: 6.4281
  phi_deg: 49.1348
  psi_deg: 85.3592
  h_m: 1032.0189
  effort: 392.3138
  incomplete: 0.0
gains:
  thtl_per_mps: 0.1414
  thtl_per_m: 0.01682
  hdot_per_h_per_s: 0.1682
  hdot_max_mps: 4.0
  theta_deg_per_hdot_mps: 1.009
  theta_deg_per_m: 0.3363
  theta_max_dev_deg: 12.0
  de_per_theta: 2.0
  de_per_q_dps: 0.5946
  de_turn_deg: 3.243
  phi_per_psi: 1.682
  phi_max_deg: 30.0
  da_per_phi: 0.3536
  da_per_phi_s: 0.07071
  da_per_p_dps: 0.1061
  dr_per_beta: 1.477
  dr_per_beta_s: 0.1189
  dr_per_r_dps: 0.25
