# expect: faults[0].at_s: 60 s is not before the mission's end; allowed: 0 to < 60 s (the longest the legs can last)
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1000}
    q: {h_m: 10}
    end: {duration_s: 60}
faults:
  - {at_s: 60, kind: engine}
