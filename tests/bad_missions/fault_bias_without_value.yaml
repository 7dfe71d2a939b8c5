# expect: faults[0].value: missing; mode bias needs it: the offset, from -10000 to 10000 m
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1000}
    q: {h_m: 10}
    end: {duration_s: 60}
faults:
  - {at_s: 10, kind: sensor, state: h_m, mode: bias, for_s: 5}
