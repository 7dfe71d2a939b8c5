"""A goto leg's chain: its track and the turns onto the next ones, and the bank they need.

:func:`goto_chain` gives the tracks and fly-by turns from a goto leg on, up to
:data:`LOOKAHEAD_M` past its point (the controller's horizon looks across a
waypoint), :func:`chain_path` the path they make, and :func:`route_bank_bound` the
soft bank bound of a route leg's target.  :class:`autopilot.mission.routing.RouteLeg`
flies them.
"""

from __future__ import annotations

import math

import numpy as np

from autopilot.core.states import VT
from autopilot.core.units import G0_MPS2
from autopilot.guidance.path import Path
from autopilot.guidance.primitives import Arc, Line
from autopilot.guidance.turns import INTERCEPT_RAD, fly_by, max_ground_speed_mps, turn_radius_m
from autopilot.mission.legs import Goto, Loiter, Mission
from autopilot.mission.targets import ROUTE_BANK_MARGIN_DEG, route_bank_limit

#: how far past the leg's end the path goes on (the next turn and tracks), m: more
#: than the controller's horizon covers (hp dT = 10 s at up to 65 m/s and a wind)
LOOKAHEAD_M = 1500.0
#: the sharpest turn at a waypoint that is flown by, deg (docs/routes.md calls sharper
#: turns reversals: one cannot join the next track without overshooting it)
MAX_FLY_BY_DEG = 120.0
#: the farthest a fly-by turn may begin before its waypoint, m: the turn then ends
#: at most this far along the next track, before the straight floors begin (1000 m,
#: docs/routes.md) with room to roll out; a 120 deg turn in a 10 m/s wind at 45 m/s would
#: begin 1146 m before (R 662 m) and was 13 m off the next track at 1000 m; its radius
#: shrinks instead, the bank bound rising with it (:func:`route_bank_bound`)
MAX_ANTICIPATION_M = 850.0
#: ... for an aircraft cruising at up to this speed (the c172p's 45 m/s), m/s; a
#: faster one's cap grows with its turn radius (:func:`anticipation_cap_m`)
CAP_CRUISE_MPS = 45.0
#: a loiter's bank bound in wind: what its downwind side needs plus this, deg, ...
LOITER_BANK_EXTRA_DEG = 2.0
#: ... and at most the bank limit plus this, deg (the floor in wind: + 10)
LOITER_BANK_WIND_MAX_DEG = 9.0


def leg_speed(leg, x) -> float:
    """The leg's airspeed set point, else the airspeed now (m/s)."""
    return float(leg.setpoints.get("vt", x[VT]))


def corner_radius_m(mission: Mission, i: int, track_in: Line, track_out: Line, x,
                    wind_ne) -> float:
    """The fly-by radius of the turn from leg ``i``'s track onto leg ``i + 1``'s.

    The turn radius at the bank limit of the leg that flies the turn (``i + 1``)
    and the largest ground speed over the turn's courses at the faster of the two
    legs' airspeeds (set points, else the airspeed now) in the wind ``wind_ne``.
    """
    legs = mission.legs
    va = max(leg_speed(legs[i], x), leg_speed(legs[i + 1], x))
    turn = math.remainder(track_out.course - track_in.course, 2.0 * math.pi)
    if abs(turn) > math.radians(MAX_FLY_BY_DEG):   # a fly-over turns past, to intercept
        turn += math.copysign(INTERCEPT_RAD, turn)
    vg = max_ground_speed_mps(va, wind_ne, track_in.course, turn)
    limit, _ = route_bank_limit(legs[i + 1], mission.settings)
    return turn_radius_m(max(vg, 1.0), limit)


def anticipation_cap_m(mission: Mission) -> float:
    """The farthest a fly-by turn may begin before its waypoint for this aircraft, m:
    :data:`MAX_ANTICIPATION_M` for an aircraft cruising at up to
    :data:`CAP_CRUISE_MPS`, growing with the square of its cruise speed beyond (with
    the turn radius).  A 737 cruising at 160 m/s turns on a radius of 6 km at 25 deg:
    capped at 850 m, its turns were cut to a radius that needed 38 deg of bank."""
    lim = mission.limits
    v = float(lim.cruise[1]) if lim is not None else CAP_CRUISE_MPS
    return MAX_ANTICIPATION_M * max(1.0, (v / CAP_CRUISE_MPS) ** 2)


def goto_chain(mission: Mission, i: int, a, x, wind_ne):
    """The tracks and turns from goto leg ``i`` on: [(track, corner or None), ...].

    The first entry is leg ``i``'s own track from ``a``; the chain goes on through the
    following goto legs while the turns are flown by and the distance past leg
    ``i``'s end is under :data:`LOOKAHEAD_M`.  Each entry's corner is the turn at its
    track's end (None: no goto follows).
    """
    legs = mission.legs
    chain = []
    start = np.asarray(a, dtype=float)
    ahead = 0.0
    k = i
    while True:
        track = Line(start, legs[k].route.point)
        nxt = k + 1
        corner = None
        if nxt < len(legs) and isinstance(legs[nxt].route, Goto):
            track_out = Line(track.b, legs[nxt].route.point)
            radius = corner_radius_m(mission, k, track, track_out, x, wind_ne)
            corner = fly_by(track, track_out, radius, math.radians(MAX_FLY_BY_DEG),
                            max_anticipation_m=anticipation_cap_m(mission))
        chain.append((track, corner))
        if k > i:
            ahead += track.length
        if corner is None or corner.arc is None or ahead > LOOKAHEAD_M:
            return chain
        start, k = track.b, nxt


def _onward(arc: Arc) -> Line:
    """The line a partial arc ends on (a 1 m step; it extends past its end)."""
    end = arc.end
    return Line(end, end + arc.tangent(end[None, :])[0])


def chain_path(chain, entry: tuple = ()) -> Path:
    """The path of a goto chain's first leg, in flying order.

    [the entry: the fly-by or the turn onto the track the leg before ended on, or the
    turn from the aircraft's course], the track up to where its turn begins, the
    turn, the next track up to its turn, ...; a fly-over's track to its point, the
    turn onto the next track (``Corner.turnaround``) and that track.  The last
    primitive extends past its end (it is never passed).  The leg's ``track`` is the
    first track, from its start to its point.
    """
    prims = list(entry)
    for j, (track, corner) in enumerate(chain):
        if corner is not None and corner.arc is not None:      # a fly-by
            prims += [Line(track.a, corner.arc.start), corner.arc]
            if j == len(chain) - 1:                      # the lookahead ends here
                prims.append(_onward(corner.arc))
            continue
        prims.append(Line(track.a, track.b))
        if corner is not None and corner.turnaround:    # a fly-over: the turn after it
            prims += list(corner.turnaround) + [_onward(corner.turnaround[-1])]
        break
    return Path(tuple(prims), chain[0][0])


def arc_bank_need_rad(arc: Arc, va: float, wind_ne) -> float:
    """The bank a partial arc needs where its ground speed is largest, rad."""
    a0, a1 = (math.atan2(*(q - arc.center)[::-1]) for q in (arc.start, arc.end))
    sweep = (arc.turn * (a1 - a0)) % (2.0 * math.pi)
    chi0 = math.atan2(*arc.tangent(arc.start[None, :])[0][::-1])
    vg = max_ground_speed_mps(va, wind_ne, chi0, arc.turn * sweep)
    return math.atan(vg * vg / (G0_MPS2 * arc.radius))


def route_bank_bound(mission: Mission, i: int, wind_ne, arcs=()) -> float | None:
    """The soft bank bound of route leg ``i``'s target, rad (None: the file's own).

    The bank limit plus ``targets.ROUTE_BANK_MARGIN_DEG``.  A turn that needs more
    (a loiter in wind where it flies downwind, its ground speed up to the airspeed plus
    the wind's: atan((Va + |w|)^2 / (g R)); a fly-by ``arcs`` of the leg whose radius
    was cut to :data:`MAX_ANTICIPATION_M`) gets at least what it needs plus
    :data:`LOITER_BANK_EXTRA_DEG`, and at most the limit plus
    :data:`LOITER_BANK_WIND_MAX_DEG` (the floor in wind is the limit + 10 deg).
    """
    leg = mission.legs[i]
    limit, explicit = route_bank_limit(leg, mission.settings)
    if explicit:
        return None
    bound = limit + math.radians(ROUTE_BANK_MARGIN_DEG)
    va = float(leg.setpoints.get("vt", mission.initial.vt_mps))
    if isinstance(leg.route, Loiter):
        vg = va + float(np.hypot(*np.asarray(wind_ne, dtype=float)[:2]))
        needs = [math.atan(vg * vg / (G0_MPS2 * leg.route.radius_m))]
    else:
        needs = [arc_bank_need_rad(a, va, wind_ne) for a in arcs
                 if isinstance(a, Arc) and a.end is not None]
    for need in needs:
        bound = min(max(bound, need + math.radians(LOITER_BANK_EXTRA_DEG)),
                    limit + math.radians(LOITER_BANK_WIND_MAX_DEG))
    return bound
