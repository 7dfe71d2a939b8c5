# expect: line 5, column 20: YAML error: '' is not a number
# found by the fuzzer: PyYAML raised IndexError
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
controller: {dt_s: !!float ''}
legs:
  - name: a
    setpoints: {vt_mps: 45, h_m: 1200}
    q: {vt_mps: 10, h_m: 10}
    end: {duration_s: 10}
