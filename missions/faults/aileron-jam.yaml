# The aileron jams at +3 deg (Stevens-Lewis: left roll; the trim is -0.65)
# 5 s before a 90 deg heading change to the right.  The controller is told 1 s later:
# it plans with the aileron fixed, the sideslip free and the bank within 15 deg, and
# rolls with the rudder's sideslip (the dihedral effect: straight flight needs about
# -9 deg of rudder and -9.4 deg of sideslip, python tools/jam_trim.py).
# tests/flight/test_fault_missions.py flies it.
mission: aileron-jam
description: "Aileron jammed at +3 deg (S-L) 5 s before a 90 deg heading change"
sensors: ideal   # the floors measure the fault's reaction on the truth
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: straight
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: 0, h_m: 1000}
    end: {duration_s: 10}
  - name: heading-change
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: 90, h_m: 1000}
    end: {duration_s: 80}
faults:
  - {at_s: 5, kind: jam, input: da_deg, value: 3}
