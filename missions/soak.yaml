# The soak test's mission (flown by tools/soak.py): one hour of flight in a
# 5 m/s wind and seeded severity-3 Dryden turbulence (sigma ~1.5 m/s at 1 km,
# docs/jsbsim-c172p.md "Wind and turbulence"). The same 10-minute block six times, so
# the first and the last 10 minutes fly the same maneuvers and their step times can
# be compared: a 200 m climb, a +90 deg heading change, a 15 deg coordinated turn
# (more than a circle) and a 200 m descent, 150 s each. Every leg lasts its duration
# (3600 s in all); settling is measured and reported only. Flown with the
# controller's defaults.
# The six blocks differ only in their leg names; keep them so.
mission: soak
description: "One hour in wind and severity-3 turbulence: six blocks of climb, heading change, turn, descent"
initial:
  h_m: 1000
  vt_mps: 45
  psi_deg: 0
  wind_ned_mps: [-4, 3, 0]
  turbulence: {severity: 3, seed: 14}
legs:
  - name: climb-1
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 0, psi_deg: "+0", h_m: 1200}
    q: {vt_mps: 10, beta_deg: 10, phi_deg: 10, psi_deg: 10, h_m: 10}
    end: {duration_s: 150, settled: {tolerances: {h_m: 20}, for_s: 10}}
  - name: heading-1
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: "+90", h_m: 1200}
    q: {vt_mps: 10, beta_deg: 1, psi_deg: 1, h_m: 10}
    end: {duration_s: 150, settled: {tolerances: {psi_deg: 5}, for_s: 10}}
  - name: turn-1
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 15, h_m: 1200}
    q: {vt_mps: 10, beta_deg: 1, phi_deg: 1, h_m: 10}
    end: {duration_s: 150, settled: {tolerances: {phi_deg: 5}, for_s: 10}}
  - name: descent-1
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 0, psi_deg: "+0", h_m: 1000}
    q: {vt_mps: 10, beta_deg: 10, phi_deg: 10, psi_deg: 10, h_m: 10}
    end: {duration_s: 150, settled: {tolerances: {h_m: 20}, for_s: 10}}
  - name: climb-2
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 0, psi_deg: "+0", h_m: 1200}
    q: {vt_mps: 10, beta_deg: 10, phi_deg: 10, psi_deg: 10, h_m: 10}
    end: {duration_s: 150, settled: {tolerances: {h_m: 20}, for_s: 10}}
  - name: heading-2
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: "+90", h_m: 1200}
    q: {vt_mps: 10, beta_deg: 1, psi_deg: 1, h_m: 10}
    end: {duration_s: 150, settled: {tolerances: {psi_deg: 5}, for_s: 10}}
  - name: turn-2
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 15, h_m: 1200}
    q: {vt_mps: 10, beta_deg: 1, phi_deg: 1, h_m: 10}
    end: {duration_s: 150, settled: {tolerances: {phi_deg: 5}, for_s: 10}}
  - name: descent-2
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 0, psi_deg: "+0", h_m: 1000}
    q: {vt_mps: 10, beta_deg: 10, phi_deg: 10, psi_deg: 10, h_m: 10}
    end: {duration_s: 150, settled: {tolerances: {h_m: 20}, for_s: 10}}
  - name: climb-3
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 0, psi_deg: "+0", h_m: 1200}
    q: {vt_mps: 10, beta_deg: 10, phi_deg: 10, psi_deg: 10, h_m: 10}
    end: {duration_s: 150, settled: {tolerances: {h_m: 20}, for_s: 10}}
  - name: heading-3
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: "+90", h_m: 1200}
    q: {vt_mps: 10, beta_deg: 1, psi_deg: 1, h_m: 10}
    end: {duration_s: 150, settled: {tolerances: {psi_deg: 5}, for_s: 10}}
  - name: turn-3
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 15, h_m: 1200}
    q: {vt_mps: 10, beta_deg: 1, phi_deg: 1, h_m: 10}
    end: {duration_s: 150, settled: {tolerances: {phi_deg: 5}, for_s: 10}}
  - name: descent-3
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 0, psi_deg: "+0", h_m: 1000}
    q: {vt_mps: 10, beta_deg: 10, phi_deg: 10, psi_deg: 10, h_m: 10}
    end: {duration_s: 150, settled: {tolerances: {h_m: 20}, for_s: 10}}
  - name: climb-4
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 0, psi_deg: "+0", h_m: 1200}
    q: {vt_mps: 10, beta_deg: 10, phi_deg: 10, psi_deg: 10, h_m: 10}
    end: {duration_s: 150, settled: {tolerances: {h_m: 20}, for_s: 10}}
  - name: heading-4
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: "+90", h_m: 1200}
    q: {vt_mps: 10, beta_deg: 1, psi_deg: 1, h_m: 10}
    end: {duration_s: 150, settled: {tolerances: {psi_deg: 5}, for_s: 10}}
  - name: turn-4
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 15, h_m: 1200}
    q: {vt_mps: 10, beta_deg: 1, phi_deg: 1, h_m: 10}
    end: {duration_s: 150, settled: {tolerances: {phi_deg: 5}, for_s: 10}}
  - name: descent-4
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 0, psi_deg: "+0", h_m: 1000}
    q: {vt_mps: 10, beta_deg: 10, phi_deg: 10, psi_deg: 10, h_m: 10}
    end: {duration_s: 150, settled: {tolerances: {h_m: 20}, for_s: 10}}
  - name: climb-5
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 0, psi_deg: "+0", h_m: 1200}
    q: {vt_mps: 10, beta_deg: 10, phi_deg: 10, psi_deg: 10, h_m: 10}
    end: {duration_s: 150, settled: {tolerances: {h_m: 20}, for_s: 10}}
  - name: heading-5
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: "+90", h_m: 1200}
    q: {vt_mps: 10, beta_deg: 1, psi_deg: 1, h_m: 10}
    end: {duration_s: 150, settled: {tolerances: {psi_deg: 5}, for_s: 10}}
  - name: turn-5
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 15, h_m: 1200}
    q: {vt_mps: 10, beta_deg: 1, phi_deg: 1, h_m: 10}
    end: {duration_s: 150, settled: {tolerances: {phi_deg: 5}, for_s: 10}}
  - name: descent-5
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 0, psi_deg: "+0", h_m: 1000}
    q: {vt_mps: 10, beta_deg: 10, phi_deg: 10, psi_deg: 10, h_m: 10}
    end: {duration_s: 150, settled: {tolerances: {h_m: 20}, for_s: 10}}
  - name: climb-6
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 0, psi_deg: "+0", h_m: 1200}
    q: {vt_mps: 10, beta_deg: 10, phi_deg: 10, psi_deg: 10, h_m: 10}
    end: {duration_s: 150, settled: {tolerances: {h_m: 20}, for_s: 10}}
  - name: heading-6
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: "+90", h_m: 1200}
    q: {vt_mps: 10, beta_deg: 1, psi_deg: 1, h_m: 10}
    end: {duration_s: 150, settled: {tolerances: {psi_deg: 5}, for_s: 10}}
  - name: turn-6
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 15, h_m: 1200}
    q: {vt_mps: 10, beta_deg: 1, phi_deg: 1, h_m: 10}
    end: {duration_s: 150, settled: {tolerances: {phi_deg: 5}, for_s: 10}}
  - name: descent-6
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 0, psi_deg: "+0", h_m: 1000}
    q: {vt_mps: 10, beta_deg: 10, phi_deg: 10, psi_deg: 10, h_m: 10}
    end: {duration_s: 150, settled: {tolerances: {h_m: 20}, for_s: 10}}
