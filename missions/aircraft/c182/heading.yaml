# Written by tools/aircraft_missions.py from the aircraft's derived limits
# (docs/aircraft.md): set points only, the controller's defaults.
mission: c182-heading
description: "c182: a 90 deg heading change at its cruise point, 1000 m and 50 m/s"
aircraft: c182
initial: {h_m: 1000, vt_mps: 50, psi_deg: 0}
legs:
  - name: heading-change
    setpoints: {vt_mps: 50, psi_deg: 90, h_m: 1000}
    end: {duration_s: 90}
