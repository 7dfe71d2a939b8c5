# expect: faults[0].input: 'flaps_deg' is not an input; allowed: thtl, de_deg, da_deg, dr_deg
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1000}
    q: {h_m: 10}
    end: {duration_s: 60}
faults:
  - {at_s: 10, kind: jam, input: flaps_deg, value: 10}
