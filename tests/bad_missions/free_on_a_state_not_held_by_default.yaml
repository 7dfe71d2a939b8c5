# expect: legs[0].setpoints.h_m: 'free' releases a state every leg holds by default, and h_m is free unless a leg gives it a set point; allowed 'free' only for beta_deg
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {vt_mps: 45, h_m: free}
    end: {duration_s: 10}
