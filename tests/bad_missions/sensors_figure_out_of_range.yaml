# expect: sensors.gps_rate_hz: 0 is out of range; allowed: from 0.2 to 20 Hz
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1000}
    end: {duration_s: 60}
sensors: {gps_rate_hz: 0}
