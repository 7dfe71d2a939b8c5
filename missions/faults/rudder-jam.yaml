# The rudder jams at +5 deg (Stevens-Lewis: nose left) 5 s before a 90 deg
# heading change to the right, against the jam.  The controller is told 1 s later and
# flies on with the ailerons and the elevator, the sideslip free (the jam sets it:
# 5.2 deg in straight flight, python tools/jam_trim.py) and the bank within 15 deg.
# tests/flight/test_fault_missions.py flies it.
mission: rudder-jam
description: "Rudder jammed at +5 deg (S-L) 5 s before a 90 deg heading change"
sensors: ideal   # the floors measure the fault's reaction on the truth
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: straight
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: 0, h_m: 1000}
    end: {duration_s: 10}
  - name: heading-change
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: 90, h_m: 1000}
    end: {duration_s: 70}
faults:
  - {at_s: 5, kind: jam, input: dr_deg, value: 5}
