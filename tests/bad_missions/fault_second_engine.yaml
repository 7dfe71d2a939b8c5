# expect: faults[1].kind: a second engine fault (faults[0] stops the engine for good); allowed: one engine fault
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1000}
    q: {h_m: 10}
    end: {duration_s: 60}
faults:
  - {at_s: 10, kind: engine}
  - {at_s: 20, kind: engine}
