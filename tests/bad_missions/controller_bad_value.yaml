# expect: controller.hc: controller setting 'hc' = 30: allowed an integer from 1 to hp = 20
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
controller: {hc: 30}
legs:
  - name: a
    setpoints: {vt_mps: 45, h_m: 1200}
    q: {vt_mps: 10, h_m: 10}
    end: {duration_s: 10}
