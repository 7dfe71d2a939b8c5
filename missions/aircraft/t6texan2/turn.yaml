# Written by tools/aircraft_missions.py from the aircraft's derived limits
# (docs/aircraft.md): set points only, the controller's defaults.
mission: t6texan2-turn
description: "t6texan2: a coordinated 20 deg turn at its cruise point, 3000 m and 89 m/s"
aircraft: t6texan2
initial: {h_m: 3000, vt_mps: 89, psi_deg: 0}
legs:
  - name: turn
    setpoints: {vt_mps: 89, phi_deg: 20, h_m: 3000}
    end: {duration_s: 90}
  - name: roll-out
    setpoints: {vt_mps: 89, phi_deg: 0, h_m: 3000}
    end: {duration_s: 30}
