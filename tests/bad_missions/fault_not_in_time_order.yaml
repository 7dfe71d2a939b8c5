# expect: faults[1].at_s: 10 s is before faults[0].at_s 20 s; allowed: faults in time order
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1000}
    q: {h_m: 10}
    end: {duration_s: 60}
faults:
  - {at_s: 20, kind: solver, for_s: 3}
  - {at_s: 10, kind: engine}
