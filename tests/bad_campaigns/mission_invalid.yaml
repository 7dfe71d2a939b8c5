# expect: bad_missions/bank_too_steep.yaml: legs[0].setpoints.phi_deg: 60 is outside the envelope
campaign: bad
mission: ../bad_missions/bank_too_steep.yaml
runs: 4
seed: 1
