# expect: initial.turbulence.severity: 9 is out of range; allowed: from 0 to 7
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0, turbulence: {severity: 9, seed: 3}}
legs:
  - name: a
    setpoints: {vt_mps: 45, h_m: 1200}
    q: {vt_mps: 10, h_m: 10}
    end: {duration_s: 10}
