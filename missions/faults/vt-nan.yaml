# The airspeed sensor reads NaN for 5 s at the end of a 90 deg heading change
# (from 14 s, as the aircraft rolls out).  Not announced: the controller's estimator
# notices and flies on its own prediction until the reading is plausible again.  The
# same flight as psi-freeze.yaml and solver.yaml but for the fault;
# tests/flight/test_fault_missions.py flies it and the fault-free flight and compares them.
mission: vt-nan
description: "Airspeed reads NaN for 5 s as a 90 deg heading change rolls out"
sensors: ideal   # the truth: the controller's own checks find the fault
#                  (missions/faults/{gps-lost,pitot-freeze,mag-bias}.yaml: real ones)
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: heading-change
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: 90, h_m: 1000}
    end: {duration_s: 60}
faults:
  - {at_s: 14, kind: sensor, state: vt_mps, mode: nan, for_s: 5}
