# expect: faults[0].for_s: an engine fault lasts to the end (the engine stays stopped); allowed keys: at_s, kind, announce_s
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1000}
    q: {h_m: 10}
    end: {duration_s: 60}
faults:
  - {at_s: 10, kind: engine, for_s: 5}
