# expect: controller.substeps: 1000000 is out of range; allowed: from 1 to 100
# loaded before, and a control step would then have taken hours
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
controller: {substeps: 1000000}
legs:
  - name: a
    setpoints: {vt_mps: 45, h_m: 1200}
    q: {vt_mps: 10, h_m: 10}
    end: {duration_s: 10}
