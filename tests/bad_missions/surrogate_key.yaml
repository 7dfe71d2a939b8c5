# expect: controller.'\ud800': unknown controller setting
# found by the fuzzer: a lone surrogate in a key made printing the message raise UnicodeEncodeError
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
controller: {"\ud800": 1}
legs:
  - name: a
    setpoints: {vt_mps: 45, h_m: 1200}
    q: {vt_mps: 10, h_m: 10}
    end: {duration_s: 10}
