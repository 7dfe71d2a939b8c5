# The GPS gives no fix for 60 s (20 to 80 s) through a 90 deg heading change
# in a 5 m/s wind, on the realistic sensors.  Not announced: the estimator flags the
# GPS lost after 1 s, holds its wind estimate and dead-reckons (ground velocity = air
# velocity + the wind), then takes the fixes again when they come back; the altitude
# (barometer) and airspeed (pitot) are measured throughout.
# tests/sensors/test_sensor_faults_flown.py flies it.
mission: gps-lost
description: "GPS lost for 60 s through a 90 deg heading change in a 5 m/s wind"
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0, wind_ned_mps: [3, -4, 0]}
sensors: realistic
legs:
  - name: straight
    setpoints: {vt_mps: 45, psi_deg: 0, h_m: 1000}
    end: {duration_s: 30}
  - name: heading-change
    setpoints: {vt_mps: 45, psi_deg: 90, h_m: 1000}
    end: {duration_s: 70}
faults:
  - {at_s: 20, kind: sensor, sensor: gps, mode: lost, for_s: 60}
