# expect: sensors: is a list; allowed: ideal, realistic or a mapping of figures
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1000}
    end: {duration_s: 60}
sensors: [ideal]
