# expect: faults[0].stuck_for_s: unknown key; allowed: at_s, kind, input, value, for_s, announce_s
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1000}
    q: {h_m: 10}
    end: {duration_s: 60}
faults:
  - {at_s: 10, kind: jam, input: da_deg, value: 3, stuck_for_s: 5}
