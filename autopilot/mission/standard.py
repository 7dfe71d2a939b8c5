"""The standard missions of an aircraft: a climb, a heading change and a coordinated
turn at its own cruise point, set points only.

``standard_missions("737")`` gives them as mission mappings (the YAML a user would
write; :func:`autopilot.mission.parse_mission` reads them), built from the aircraft's
derived limits (:func:`autopilot.model.envelope.limits_for`): its cruise point, its
ceiling and its speed.  ``tools/aircraft_missions.py`` writes them into
``missions/aircraft/<name>/``; ``autopilot compare --aircraft NAME`` flies the three
chained (:func:`standard_tour`) for its log.

The sizes, each a fact of the aircraft rather than a choice per aircraft:

* the climb: :data:`CLIMB_M` above the cruise altitude, or less for an aircraft that
  climbs slowly (what half its best climb rate gains in :data:`CLIMB_S`: JSBSim's
  pa28 climbs at 0.5 m/s at full throttle at 500 m) or is near its ceiling (half the
  way to it), given :data:`CLIMB_S` of flight;
* the heading change: 90 deg, given the time the envelope's heading-rate floor
  allows (``autopilot.guidance.turns.heading_rate_dps``) and :data:`SETTLE_S` more;
* the turn: :data:`TURN_BANK_DEG` of bank for :data:`TURN_S`, then wings level.
"""

from __future__ import annotations

import math

from autopilot.guidance.turns import heading_rate_dps

#: climb height, m, and the flight it is given, s
CLIMB_M = 300.0
CLIMB_S = 300.0
#: the heading change, deg
HEADING_CHANGE_DEG = 90.0
#: time given past the heading-rate floor's, s (the envelope's 15 s extra, and more)
SETTLE_S = 60.0
#: the coordinated turn's bank, deg, and its duration, s; the roll-out's duration, s
TURN_BANK_DEG = 20.0
TURN_S = 90.0
ROLL_OUT_S = 30.0


def _aircraft_key(aircraft):
    """``aircraft:`` as a mission file writes it."""
    return str(aircraft)


def standard_legs(lim) -> dict:
    """The legs of each standard mission, from the aircraft's limits.

    Parameters
    ----------
    lim : autopilot.core.bounds.AircraftLimits

    Returns
    -------
    dict
        {"climb": [leg], "heading": [leg], "turn": [leg, leg]}, each leg a mapping.
    """
    h, vt = (float(v) for v in lim.cruise)
    top = float(lim.envelope["h"][1])
    dh = min(CLIMB_M, 10.0 * math.floor((top - h) / 20.0))
    if math.isfinite(lim.climb_mps):
        dh = min(dh, 10.0 * math.floor(0.5 * lim.climb_mps * CLIMB_S / 10.0))
    rate = heading_rate_dps(vt, 4.0)
    heading_s = 10.0 * math.ceil((HEADING_CHANGE_DEG / rate + SETTLE_S) / 10.0)
    climb = [{"name": "climb", "setpoints": {"vt_mps": vt, "psi_deg": 0, "h_m": h + dh},
              "end": {"duration_s": CLIMB_S}}] if dh >= 50.0 else []
    return {
        "climb": climb,
        "heading": [{"name": "heading-change",
                     "setpoints": {"vt_mps": vt, "psi_deg": HEADING_CHANGE_DEG, "h_m": h},
                     "end": {"duration_s": heading_s}}],
        "turn": [{"name": "turn", "setpoints": {"vt_mps": vt, "phi_deg": TURN_BANK_DEG,
                                                "h_m": h},
                  "end": {"duration_s": TURN_S}},
                 {"name": "roll-out", "setpoints": {"vt_mps": vt, "phi_deg": 0, "h_m": h},
                  "end": {"duration_s": ROLL_OUT_S}}],
    }


def standard_missions(aircraft="c172p", configuration: dict | None = None) -> dict:
    """The aircraft's standard missions as mission mappings, by name.

    Parameters
    ----------
    aircraft : str or Path
    configuration : dict, optional

    Returns
    -------
    dict
        {"climb": mapping, "heading": mapping, "turn": mapping}; the climb is left out
        for an aircraft whose ceiling is less than 100 m above its cruise point.

    Raises
    ------
    AutopilotError
        The aircraft does not exist, is refused, or does not trim.
    """
    from autopilot.model.envelope import limits_for

    lim = limits_for(aircraft, configuration)
    h, vt = (float(v) for v in lim.cruise)
    out = {}
    words = {"climb": "a climb", "heading": "a 90 deg heading change",
             "turn": f"a coordinated {TURN_BANK_DEG:g} deg turn"}
    for kind, legs in standard_legs(lim).items():
        if not legs:
            continue
        m = {"mission": f"{lim.aircraft}-{kind}",
             "description": f"{lim.aircraft}: {words[kind]} at its cruise point, "
                            f"{h:g} m and {vt:g} m/s",
             "aircraft": _aircraft_key(aircraft),
             "initial": {"h_m": h, "vt_mps": vt, "psi_deg": 0},
             "legs": legs}
        if configuration:
            m["configuration"] = dict(configuration)
        out[kind] = m
    return out


def standard_tour(aircraft="c172p", configuration: dict | None = None) -> dict:
    """The standard missions chained into one (climb, heading change, turn, roll-out),
    each leg flown from where the last one ended: a mapping as ``standard_missions``.
    """
    missions = standard_missions(aircraft, configuration)
    first = next(iter(missions.values()))
    legs = []
    top = None
    for m in missions.values():
        for leg in m["legs"]:
            leg = {**leg, "setpoints": dict(leg["setpoints"])}
            if top is not None:
                leg["setpoints"]["h_m"] = top    # stay at the climb's altitude
            if leg["name"] == "heading-change" and "psi_deg" in leg["setpoints"]:
                leg["setpoints"]["psi_deg"] = HEADING_CHANGE_DEG
            legs.append(leg)
        if m["legs"] and m["legs"][0]["name"] == "climb":
            top = m["legs"][0]["setpoints"]["h_m"]
    return {**first, "mission": first["mission"].rsplit("-", 1)[0] + "-tour",
            "description": f"{first['description'].split(':')[0]}: its standard "
                           "missions in one flight", "legs": legs}


__all__ = ["standard_legs", "standard_missions", "standard_tour"]
