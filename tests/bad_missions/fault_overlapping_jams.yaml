# expect: faults[1].input: dr_deg is jammed already, by faults[0] until 20 s; allowed: one such fault at a time (this one after that one ends)
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1000}
    q: {h_m: 10}
    end: {duration_s: 60}
faults:
  - {at_s: 10, kind: jam, input: dr_deg, value: 5, for_s: 10}
  - {at_s: 15, kind: jam, input: dr_deg, value: -5}
