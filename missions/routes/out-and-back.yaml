# Out and back in a 10 m/s crosswind: 8 km north and 8 km back south, the
# wind from the east (the air moves west) crabbing the aircraft 12.8 deg into it; the
# turn at the far end is a reversal (180 deg), flown over: the floors hold on the way
# back from 2000 m after the turn on.
mission: out-and-back
description: "8 km north and back in a 10 m/s wind from the east, 1000 m, 45 m/s"
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0, wind_ned_mps: [0, -10, 0]}
legs:
  - name: out
    goto: {north_m: 8000, east_m: 0}
    setpoints: {vt_mps: 45, h_m: 1000}
  - name: back
    goto: {north_m: 0, east_m: 0}
    setpoints: {vt_mps: 45, h_m: 1000}
