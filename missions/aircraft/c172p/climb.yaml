# Written by tools/aircraft_missions.py from the aircraft's derived limits
# (docs/aircraft.md): set points only, the controller's defaults.
mission: c172p-climb
description: "c172p: a climb at its cruise point, 1000 m and 45 m/s"
aircraft: c172p
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: climb
    setpoints: {vt_mps: 45, psi_deg: 0, h_m: 1300}
    end: {duration_s: 300}
