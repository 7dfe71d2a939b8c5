# expect: faults[1].sensor: the gps.xN_m sensor has failed already, by faults[0] until 40 s; allowed: one such fault at a time
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1000}
    end: {duration_s: 60}
faults:
  - {at_s: 10, kind: sensor, sensor: gps, mode: lost, for_s: 30}
  - {at_s: 20, kind: sensor, sensor: gps, axis: xN_m, mode: bias, value: 5}
