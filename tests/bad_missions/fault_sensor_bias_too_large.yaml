# expect: faults[0].value: 200 is out of range; allowed: from -180 to 180 deg
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1000}
    end: {duration_s: 60}
faults:
  - {at_s: 10, kind: sensor, sensor: mag, mode: bias, value: 200}
