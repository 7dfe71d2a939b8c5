# The pitot tube freezes (ice) at 10 s, as a level speed change 45 -> 52 m/s
# begins, and stays frozen.  Not announced: the estimator flags it frozen when its
# reading stops changing (0.2 s at 20 Hz), stops fusing it and holds its wind
# estimate; the airspeed then comes from the GPS ground velocity less the wind.
# tests/sensors/test_sensor_faults_flown.py flies it.
mission: pitot-freeze
description: "Pitot frozen at 10 s as a level speed change 45 -> 52 m/s begins"
initial: {h_m: 1200, vt_mps: 45, psi_deg: 30, wind_ned_mps: [-3, 2, 0]}
sensors: realistic
legs:
  - name: cruise
    setpoints: {vt_mps: 45, psi_deg: 30, h_m: 1200}
    end: {duration_s: 10}
  - name: speed-up
    setpoints: {vt_mps: 52, psi_deg: 30, h_m: 1200}
    end: {duration_s: 90}
faults:
  - {at_s: 10, kind: sensor, sensor: pitot, mode: freeze}
