# Written by tools/aircraft_missions.py from the aircraft's derived limits
# (docs/aircraft.md): set points only, the controller's defaults.
mission: pa28-climb
description: "pa28: a climb at its cruise point, 500 m and 43 m/s"
aircraft: pa28
initial: {h_m: 500, vt_mps: 43, psi_deg: 0}
legs:
  - name: climb
    setpoints: {vt_mps: 43, psi_deg: 0, h_m: 580}
    end: {duration_s: 300}
