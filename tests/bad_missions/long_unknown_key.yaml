# expect: initial.'11111111111111111111'...: unknown key; allowed: h_m, vt_mps, psi_deg
# found by the fuzzer: a key is echoed cut short and quoted, not 200 digits long
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0, "11111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111111": 1}
legs:
  - name: a
    setpoints: {vt_mps: 45, h_m: 1200}
    q: {vt_mps: 10, h_m: 10}
    end: {duration_s: 10}
