# expect: faults[0].sensor: 'lidar' is not a sensor; allowed: gps, pitot, baro, mag, gyro, accel
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1000}
    end: {duration_s: 60}
faults:
  - {at_s: 10, kind: sensor, sensor: lidar, mode: lost}
