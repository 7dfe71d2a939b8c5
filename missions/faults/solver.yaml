# Every QP of the controller fails for 3 s as the aircraft rolls out of a
# 90 deg heading change (from 14 s): each of those steps is a flagged fallback (the
# previous plan's next control), and the controller tracks normally again afterwards.
# The same flight as vt-nan.yaml and psi-freeze.yaml but for the fault.
mission: solver
description: "The solver fails for 3 s as a 90 deg heading change rolls out"
sensors: ideal   # the floors measure the fault's reaction on the truth
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: heading-change
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: 90, h_m: 1000}
    end: {duration_s: 60}
faults:
  - {at_s: 14, kind: solver, for_s: 3}
