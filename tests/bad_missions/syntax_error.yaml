# expect: line 6, column 4: YAML error: expected <block end>
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
   setpoints: {h_m: 1200

