# Written by tools/aircraft_missions.py from the aircraft's derived limits
# (docs/aircraft.md): set points only, the controller's defaults.
mission: pa28-turn
description: "pa28: a coordinated 20 deg turn at its cruise point, 500 m and 43 m/s"
aircraft: pa28
initial: {h_m: 500, vt_mps: 43, psi_deg: 0}
legs:
  - name: turn
    setpoints: {vt_mps: 43, phi_deg: 20, h_m: 500}
    end: {duration_s: 90}
  - name: roll-out
    setpoints: {vt_mps: 43, phi_deg: 0, h_m: 500}
    end: {duration_s: 30}
