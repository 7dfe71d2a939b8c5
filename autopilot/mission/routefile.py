"""Route legs in a mission file: ``goto`` and ``loiter``, their ends and their checks.

A leg with ``goto: {north_m, east_m}`` flies the track from the previous goto point
(or from where the aircraft is when the leg starts) to that point; a leg with
``loiter: {north_m, east_m, radius_m, direction}`` circles the point (docs/missions.md,
"Routes").  Positions are metres north and east of where the mission starts (the
log's ``xN_m``, ``yE_m``).  Parsed into :class:`autopilot.mission.legs.Goto` and
:class:`~autopilot.mission.legs.Loiter`; every mistake is one line through the
mission's :class:`autopilot.core.yamldoc.Checker`, like the rest of the file.

Checks made here, besides keys and types: a route leg holds no heading, bank or
position set point (the path decides them); a loiter's radius is at least the
turn radius at the leg's speed and bank limit in calm air, V^2 / (g tan(phi_max));
a goto point is at least :data:`MIN_SEPARATION_M` from the previous goto point (or
from the start, for a first leg); a loiter ends on ``duration_s`` or ``turns``.
"""

from __future__ import annotations

import math

import numpy as np

from autopilot.core.yamldoc import Checker
from autopilot.core.yamldoc import fmt as _fmt
from autopilot.core.yamldoc import kind as _kind
from autopilot.core.yamldoc import names as _names
from autopilot.guidance.turns import turn_radius_m
from autopilot.mission.legs import Goto, Loiter
from autopilot.mission.targets import route_bank_limit

#: the keys that make a leg a route leg
ROUTE_KEYS = ("goto", "loiter")
GOTO_KEYS = ("north_m", "east_m")
LOITER_KEYS = ("north_m", "east_m", "radius_m", "direction")
DIRECTIONS = ("left", "right")
#: states a route leg may not give set points for: its path decides them
PATH_DECIDES = ("psi", "phi", "xN", "yE")
#: how far from the start a route point may be, m (a mission flown at 45 m/s covers
#: 160 km an hour; the flat-earth model is not meant for more)
MAX_DISTANCE_M = 500_000.0
#: a goto point closer than this to the previous one is "on top of it": a track the
#: aircraft flies in two seconds, with no direction to settle on, m
MIN_SEPARATION_M = 100.0
#: the largest loiter radius, m, and the most turns a loiter may count
MAX_RADIUS_M = 50_000.0
MAX_TURNS = 1000.0
#: a route leg without duration_s or max_s ends at the latest after this many times
#: the time its distance takes at its airspeed, plus the margin (a headwind, a
#: capture turn): a safety cap, marked ``max_s`` in the summary when it ends the leg
TIME_CAP_FACTOR = 3.0
TIME_CAP_MARGIN_S = 300.0
#: the tailwind a set-point leg before a route leg may have flown in, m/s: with the
#: envelope's top speed, how far from the last route point it may have gone
_TAILWIND_MPS = 30.0


def parse_route(c: Checker, raw: dict, kp: str):
    """The ``goto`` or ``loiter`` of a leg mapping (None for a set-point leg).

    Parameters
    ----------
    c : Checker
    raw : dict
        The leg's mapping.
    kp : str
        Its key path (``legs[2]``).

    Returns
    -------
    Goto, Loiter or None
    """
    if "goto" in raw and "loiter" in raw:
        c.fail(kp, "has both goto and loiter; allowed: one of them (a leg flies to a "
               "point or circles one)")
    if "goto" in raw:
        g = c.mapping(raw["goto"], f"{kp}.goto", GOTO_KEYS, ())
        return Goto(*(_position(c, g[k], f"{kp}.goto.{k}") for k in GOTO_KEYS))
    if "loiter" in raw:
        lo = c.mapping(raw["loiter"], f"{kp}.loiter", LOITER_KEYS, ())
        north = _position(c, lo["north_m"], f"{kp}.loiter.north_m")
        east = _position(c, lo["east_m"], f"{kp}.loiter.east_m")
        radius = c.number(lo["radius_m"], f"{kp}.loiter.radius_m", 0.0, MAX_RADIUS_M, "m",
                          lo_open=True)
        d = lo["direction"]
        if not isinstance(d, str) or d not in DIRECTIONS:
            c.fail(f"{kp}.loiter.direction", f"is {_kind(d)}; allowed: left "
                   "(counter-clockwise seen from above, north up) or right (clockwise)")
        return Loiter(north, east, radius, d)
    return None


def _position(c: Checker, v, kp: str) -> float:
    return c.number(v, kp, -MAX_DISTANCE_M, MAX_DISTANCE_M, "m (from where the mission "
                    "starts)")


def check_setpoints(c: Checker, setpoints_raw: dict, kp: str, state_keys: dict) -> None:
    """Refuse set points a route leg's path decides (heading, bank, position).

    Parameters
    ----------
    c : Checker
    setpoints_raw : dict
        The leg's ``setpoints:`` mapping as written.
    kp : str
        The leg's key path.
    state_keys : dict
        File key -> state name (``autopilot.mission.keys.STATE_KEYS``).
    """
    for key in setpoints_raw:
        if state_keys.get(key) in PATH_DECIDES:
            decided = _names([k for k, n in state_keys.items() if n in PATH_DECIDES])
            c.fail(f"{kp}.setpoints.{key}", "a route leg's path decides it; allowed on a "
                   f"goto or loiter leg: set points of the other states, not {decided}")


def end_keys(route) -> tuple:
    """The ``end:`` keys a leg may have (``turns`` only on a loiter)."""
    return ("duration_s", "settled", "max_s") + (("turns",) if isinstance(route, Loiter)
                                                 else ())


def parse_turns(c: Checker, raw: dict, kp: str, route) -> float | None:
    """A loiter's ``end.turns`` (None when absent); checks a loiter has an end.

    Parameters
    ----------
    c : Checker
    raw : dict
        The leg's ``end:`` mapping (already checked for unknown keys).
    kp : str
        Its key path (``legs[2].end``).
    route : Goto, Loiter or None

    Returns
    -------
    float or None
    """
    if isinstance(route, Loiter) and "duration_s" not in raw and "turns" not in raw:
        c.fail(kp, "has neither duration_s nor turns; allowed: duration_s and/or turns "
               "(a loiter ends on time or on the turns flown around its centre)")
    if "turns" not in raw:
        return None
    return c.number(raw["turns"], f"{kp}.turns", 0.0, MAX_TURNS, "turns", lo_open=True)


def time_cap_s(distance_m: float, vt_mps: float) -> float:
    """The implied longest time of a route leg over ``distance_m`` at ``vt_mps``."""
    return TIME_CAP_FACTOR * float(distance_m) / max(float(vt_mps), 1.0) + TIME_CAP_MARGIN_S


def check_routes(c: Checker, legs: list, initial, settings, lim) -> None:
    """The mission-wide route checks, and each route leg's implied time cap.

    Every loiter radius against the turn radius at the leg's speed (its ``vt_mps``
    set point, else the last one before it, else the initial airspeed) and bank
    limit in calm air; every goto point against the previous goto point (or the
    start).  A route leg without ``duration_s`` or ``max_s`` gets ``end.max_s`` from
    :func:`time_cap_s` over the farthest it may have to fly (from the last route
    point before it, and as far as the set-point legs in between may have gone).

    Parameters
    ----------
    c : Checker
    legs : list of Leg
        Modified in place (the implied caps).
    initial : InitialCondition
    settings : MPCSettings
    lim : autopilot.core.bounds.AircraftLimits
        The aircraft's limits: a set-point leg may have flown at up to its envelope's
        top speed in a :data:`_TAILWIND_MPS` tailwind.
    """
    fastest = float(lim.envelope["vt"][1]) + _TAILWIND_MPS
    speed = initial.vt_mps
    known, spread = np.zeros(2), 0.0    # the last route point and how far from it
    prev_goto = np.zeros(2)             # the track's start for a first goto leg
    for i, leg in enumerate(legs):
        speed = leg.setpoints.get("vt", speed)
        r = leg.route
        if r is None:
            spread += fastest * leg.end.longest_s
            prev_goto = None
            continue
        kp = f"legs[{i}]"
        if isinstance(r, Loiter):
            _check_radius(c, leg, r, kp, speed, settings)
        elif prev_goto is not None:
            gap = float(np.hypot(*(r.point - prev_goto)))
            if gap < MIN_SEPARATION_M:
                where = ("where the mission starts" if i == 0 else
                         f"the goto point of legs[{i - 1}]")
                c.fail(f"{kp}.goto", f"({_fmt(r.north_m)}, {_fmt(r.east_m)}) is "
                       f"{gap:.0f} m from {where}; allowed: a point at least "
                       f"{MIN_SEPARATION_M:g} m from it")
        distance = float(np.hypot(*(r.point - known))) + spread
        if isinstance(r, Loiter):
            distance += r.radius_m + 2.0 * math.pi * r.radius_m * (leg.end.turns or 0.0)
        if leg.end.duration_s is None and leg.end.max_s is None:
            leg.end.max_s = time_cap_s(distance, speed)
            leg.end.max_implied = True
        known, spread = r.point, (r.radius_m if isinstance(r, Loiter) else 0.0)
        prev_goto = r.point if isinstance(r, Goto) else None


def _check_radius(c: Checker, leg, r: Loiter, kp: str, speed: float, settings) -> None:
    limit, _ = route_bank_limit(leg, settings)
    least = turn_radius_m(speed, limit)
    if r.radius_m < least - 1e-9:
        c.fail(f"{kp}.loiter.radius_m", f"{_fmt(r.radius_m)} m is under the turn radius "
               f"at {_fmt(speed)} m/s and the {math.degrees(limit):g} deg bank limit in "
               f"calm air, V^2 / (g tan(phi_max)) = {least:.0f} m; allowed: a radius of "
               f"at least {math.ceil(least):g} m (or a lower speed or a higher bank "
               "limit)")


def describe(route) -> dict:
    """A route leg's route in plain numbers, for ``autopilot check``."""
    if isinstance(route, Goto):
        return {"goto": {"north_m": route.north_m, "east_m": route.east_m}}
    return {"loiter": {"north_m": route.north_m, "east_m": route.east_m,
                       "radius_m": route.radius_m, "direction": route.direction}}


__all__ = ["DIRECTIONS", "GOTO_KEYS", "LOITER_KEYS", "MIN_SEPARATION_M", "ROUTE_KEYS",
           "check_routes", "check_setpoints", "describe", "end_keys", "parse_route",
           "parse_turns", "time_cap_s"]
