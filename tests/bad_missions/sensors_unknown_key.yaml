# expect: sensors.gps_noise: unknown key; allowed: imu_rate_hz
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: a
    setpoints: {h_m: 1000}
    end: {duration_s: 60}
sensors: {gps_noise: 1}
