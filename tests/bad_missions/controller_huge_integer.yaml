# expect: controller.hc: 1e+130 is out of range; allowed: from 1 to 400
# found by the fuzzer: the value used to be echoed back with all its 131 digits
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
controller: {hc: 10000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000000}
legs:
  - name: a
    setpoints: {vt_mps: 45, h_m: 1200}
    q: {vt_mps: 10, h_m: 10}
    end: {duration_s: 10}
