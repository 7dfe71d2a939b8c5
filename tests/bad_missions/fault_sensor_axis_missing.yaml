# expect: faults[0].axis: missing; gyro bias needs it: p_dps, q_dps, r_dps
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1000}
    end: {duration_s: 60}
faults:
  - {at_s: 10, kind: sensor, sensor: gyro, mode: bias, value: 0.5}
