# expect: faults[0].mode: 'lost' is not a mode of gyro; allowed: nan, freeze, bias
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1000}
    end: {duration_s: 60}
faults:
  - {at_s: 10, kind: sensor, sensor: gyro, axis: r_dps, mode: lost}
