# The heading sensor freezes for 5 s as the aircraft rolls out of a 90 deg
# heading change (frozen at 63 deg from 14 s while the heading goes on to 88).  Not
# announced: the controller's estimator sees a reading that does not move while its
# model says the heading does, and flies on its prediction (with sensor_checks: false
# the heading overshoots to 100 deg).  The same flight as vt-nan.yaml and solver.yaml
# but for the fault.
mission: psi-freeze
description: "Heading frozen for 5 s as a 90 deg heading change rolls out"
sensors: ideal   # the truth: the controller's own checks find the fault
#                  (missions/faults/{gps-lost,pitot-freeze,mag-bias}.yaml: real ones)
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: heading-change
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: 90, h_m: 1000}
    end: {duration_s: 60}
faults:
  - {at_s: 14, kind: sensor, state: psi_deg, mode: freeze, for_s: 5}
