# Written by tools/aircraft_missions.py from the aircraft's derived limits
# (docs/aircraft.md): set points only, the controller's defaults.
mission: t6texan2-heading
description: "t6texan2: a 90 deg heading change at its cruise point, 3000 m and 89 m/s"
aircraft: t6texan2
initial: {h_m: 3000, vt_mps: 89, psi_deg: 0}
legs:
  - name: heading-change
    setpoints: {vt_mps: 89, psi_deg: 90, h_m: 3000}
    end: {duration_s: 100}
