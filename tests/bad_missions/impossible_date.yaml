# expect: line 5, column 8: YAML error: cannot read this value as 'timestamp'
# found by the fuzzer: PyYAML raised ValueError (month must be in 1..12)
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
notes: 2001-13-45
legs:
  - name: a
    setpoints: {vt_mps: 45, h_m: 1200}
    q: {vt_mps: 10, h_m: 10}
    end: {duration_s: 10}
