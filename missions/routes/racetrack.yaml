# A racetrack in a 6 m/s wind: two 5 km straights 1.5 km apart joined by half circles
# (loiters of half a turn, radius 750 m, clockwise), flown twice.  Each straight's
# track starts where the aircraft is when the half circle ends.
mission: racetrack
description: "Two laps of a 5 km racetrack with 750 m half circles, 6 m/s wind from the north-west"
initial: {h_m: 1200, vt_mps: 45, psi_deg: 0, wind_ned_mps: [-4.24, 4.24, 0]}
legs:
  - name: up-1
    goto: {north_m: 5000, east_m: 0}
    setpoints: {vt_mps: 45, h_m: 1200}
  - name: far-turn-1
    loiter: {north_m: 5000, east_m: 750, radius_m: 750, direction: right}
    setpoints: {vt_mps: 45, h_m: 1200}
    end: {turns: 0.5}
  - name: down-1
    goto: {north_m: 0, east_m: 1500}
    setpoints: {vt_mps: 45, h_m: 1200}
  - name: near-turn-1
    loiter: {north_m: 0, east_m: 750, radius_m: 750, direction: right}
    setpoints: {vt_mps: 45, h_m: 1200}
    end: {turns: 0.5}
  - name: up-2
    goto: {north_m: 5000, east_m: 0}
    setpoints: {vt_mps: 45, h_m: 1200}
  - name: far-turn-2
    loiter: {north_m: 5000, east_m: 750, radius_m: 750, direction: right}
    setpoints: {vt_mps: 45, h_m: 1200}
    end: {turns: 0.5}
  - name: down-2
    goto: {north_m: 0, east_m: 1500}
    setpoints: {vt_mps: 45, h_m: 1200}
