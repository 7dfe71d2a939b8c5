# expect: faults[0].announce_s: unknown key; allowed: at_s, kind, state, mode, value, for_s
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1000}
    q: {h_m: 10}
    end: {duration_s: 60}
faults:
  - {at_s: 10, kind: sensor, state: psi_deg, mode: freeze, announce_s: 1}
