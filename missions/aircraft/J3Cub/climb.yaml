# Written by tools/aircraft_missions.py from the aircraft's derived limits
# (docs/aircraft.md): set points only, the controller's defaults.
mission: J3Cub-climb
description: "J3Cub: a climb at its cruise point, 1000 m and 29 m/s"
aircraft: J3Cub
initial: {h_m: 1000, vt_mps: 29, psi_deg: 0}
legs:
  - name: climb
    setpoints: {vt_mps: 29, psi_deg: 0, h_m: 1300}
    end: {duration_s: 300}
