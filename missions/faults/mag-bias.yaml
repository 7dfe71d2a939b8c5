# The magnetometer reads 10 deg off from 20 s on (a new load near it), in
# the middle of a 90 deg heading change, on the realistic sensors.  Not announced: its
# innovations leave the estimator's gate, it is flagged inconsistent after 1 s and no
# longer fused; the heading comes from the gyros and the GPS track (the turn, the
# sideslip aid).  tests/sensors/test_sensor_faults_flown.py flies it.
mission: mag-bias
description: "Magnetometer 10 deg off from 20 s, in a 90 deg heading change"
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
sensors: realistic
legs:
  - name: straight
    setpoints: {vt_mps: 45, psi_deg: 0, h_m: 1000}
    end: {duration_s: 15}
  - name: heading-change
    setpoints: {vt_mps: 45, psi_deg: 90, h_m: 1000}
    end: {duration_s: 75}
faults:
  - {at_s: 20, kind: sensor, sensor: mag, mode: bias, value: 10}
