# expect: YAML error: could not determine a constructor for the tag
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
exploit: !!python/object/apply:os.system ["echo pwned > /tmp/autopilot-pwned"]
legs:
  - name: a
    setpoints: {vt_mps: 45, h_m: 1200}
    q: {vt_mps: 10, h_m: 10}
    end: {duration_s: 10}
