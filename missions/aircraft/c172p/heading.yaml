# Written by tools/aircraft_missions.py from the aircraft's derived limits
# (docs/aircraft.md): set points only, the controller's defaults.
mission: c172p-heading
description: "c172p: a 90 deg heading change at its cruise point, 1000 m and 45 m/s"
aircraft: c172p
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: heading-change
    setpoints: {vt_mps: 45, psi_deg: 90, h_m: 1000}
    end: {duration_s: 90}
