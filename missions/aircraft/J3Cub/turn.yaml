# Written by tools/aircraft_missions.py from the aircraft's derived limits
# (docs/aircraft.md): set points only, the controller's defaults.
mission: J3Cub-turn
description: "J3Cub: a coordinated 20 deg turn at its cruise point, 1000 m and 29 m/s"
aircraft: J3Cub
initial: {h_m: 1000, vt_mps: 29, psi_deg: 0}
legs:
  - name: turn
    setpoints: {vt_mps: 29, phi_deg: 20, h_m: 1000}
    end: {duration_s: 90}
  - name: roll-out
    setpoints: {vt_mps: 29, phi_deg: 0, h_m: 1000}
    end: {duration_s: 30}
