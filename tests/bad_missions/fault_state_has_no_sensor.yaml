# expect: faults[0].state: alpha_deg has no sensor of its own with real sensors (the estimator computes it); allowed: vt_mps
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1000}
    end: {duration_s: 60}
faults:
  - {at_s: 10, kind: sensor, state: alpha_deg, mode: freeze}
