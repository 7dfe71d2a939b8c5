# expect: plant.payload_kg: 300 is out of range; allowed: from -80 to 235 kg
mission: bad
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
plant: {payload_kg: 300}
legs:
  - name: a
    setpoints: {h_m: 1000}
    q: {h_m: 10}
    end: {duration_s: 10}
