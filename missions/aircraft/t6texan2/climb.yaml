# Written by tools/aircraft_missions.py from the aircraft's derived limits
# (docs/aircraft.md): set points only, the controller's defaults.
mission: t6texan2-climb
description: "t6texan2: a climb at its cruise point, 3000 m and 89 m/s"
aircraft: t6texan2
initial: {h_m: 3000, vt_mps: 89, psi_deg: 0}
legs:
  - name: climb
    setpoints: {vt_mps: 89, psi_deg: 0, h_m: 3300}
    end: {duration_s: 300}
