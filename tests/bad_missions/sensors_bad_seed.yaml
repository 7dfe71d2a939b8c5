# expect: sensors.seed: -1 is out of range; allowed: from 0 to 2147483647
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1000}
    end: {duration_s: 60}
sensors: {seed: -1}
