# An engine failure: the engine stops at 1500 m in level flight.  The controller
# is told 1 s later (the default announce_s) and glides from then on: the c172p's
# best-glide airspeed (autopilot.mission.targets.BEST_GLIDE_VT_MPS), wings level, the heading
# held, the altitude free.  tests/flight/test_fault_missions.py flies it.
mission: engine-out
description: "Engine failure at 1500 m, level at 45 m/s: glide on the heading at best glide"
sensors: ideal   # the floors measure the fault's reaction on the truth
initial: {h_m: 1500, vt_mps: 45, psi_deg: 0}
legs:
  - name: cruise
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 0, psi_deg: 0, h_m: 1500}
    end: {duration_s: 160}
faults:
  - {at_s: 10, kind: engine}
