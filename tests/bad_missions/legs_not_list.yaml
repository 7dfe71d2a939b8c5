# expect: legs: is a mapping; allowed: a non-empty list
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs: {name: a}
