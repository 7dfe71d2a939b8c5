# Written by tools/aircraft_missions.py from the aircraft's derived limits
# (docs/aircraft.md): set points only, the controller's defaults.
mission: pa28-heading
description: "pa28: a 90 deg heading change at its cruise point, 500 m and 43 m/s"
aircraft: pa28
initial: {h_m: 500, vt_mps: 43, psi_deg: 0}
legs:
  - name: heading-change
    setpoints: {vt_mps: 43, psi_deg: 90, h_m: 500}
    end: {duration_s: 90}
