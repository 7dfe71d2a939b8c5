# The c182's standard heading change (missions/aircraft/c182/heading.yaml: set points
# only, the controller's defaults for the c182) as a campaign's base, with a settle
# band for rough air (heading within 5 deg for 10 s). The campaign sets the change.
mission: c182-heading
description: "c182: a heading change on the defaults, settle band for rough air"
aircraft: c182
initial: {h_m: 1000, vt_mps: 50, psi_deg: 0}
legs:
  - name: heading-change
    setpoints: {vt_mps: 50, psi_deg: "+90", h_m: 1000}
    end:
      duration_s: 130
      settled: {tolerances: {psi_deg: 5}, for_s: 10}   # measured, judged by the campaign
