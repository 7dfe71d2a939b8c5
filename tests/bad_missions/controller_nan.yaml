# expect: controller.tol: nan is not finite; allowed: a number
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
controller: {tol: .nan}
legs:
  - name: a
    setpoints: {vt_mps: 45, h_m: 1000}
    end: {duration_s: 10}
