# expect: controller.dt_s: 1e+308 s; allowed: a whole number of JSBSim steps
# found by tests/mission/test_fuzz_loaders.py: used to raise OverflowError (round(inf))
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
controller: {dt_s: 1e308}
legs:
  - name: a
    setpoints: {vt_mps: 45, h_m: 1200}
    q: {vt_mps: 10, h_m: 10}
    end: {duration_s: 10}
