# expect: faults[0].input: a throttle jam lasting until the end, past the engine fault at 20 s; allowed: a throttle jam that ends before the engine stops
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1000}
    q: {h_m: 10}
    end: {duration_s: 60}
faults:
  - {at_s: 10, kind: jam, input: thtl, value: 0.5}
  - {at_s: 20, kind: engine}
