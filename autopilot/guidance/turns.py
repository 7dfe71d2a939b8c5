"""How a route turns: the radius at a bank, the ground speed in wind, the turns
between tracks.

The route planner (:mod:`autopilot.mission.routing`) joins a route's tracks with
these: :func:`fly_by`, the arc tangent to both tracks at a waypoint (or a fly-over's
turn-around, a :class:`Corner`); :func:`turn_onto`, a turn past a track's direction
and a straight intercept onto it; :func:`s_turn_onto`, two turns onto a track's
line; :func:`turn_around`, the arc from a course by a given turn.  The radius they
fly is :func:`turn_radius_m` at the ground speed of :func:`ground_speed_mps` (the
largest over a turn, :func:`max_ground_speed_mps`).  Built from the primitives of
:mod:`autopilot.guidance.primitives`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from autopilot.core.units import G0_MPS2
from autopilot.guidance.primitives import Arc, Line, direction, wrap_angle

#: a heading change is given the rate of a turn at 80 % of a 25 deg bank, at most the floor
HEADING_BANK_DEG = 25.0
HEADING_RATE_MARGIN = 0.8


def heading_rate_dps(vt_mps: float, floor_dps: float) -> float:
    """The heading rate a heading change is given at vt: min(floor, 0.8 g tan(25)/V)."""
    if not vt_mps > 0:
        return floor_dps
    turn = HEADING_RATE_MARGIN * G0_MPS2 * math.tan(math.radians(HEADING_BANK_DEG)) / vt_mps
    return float(min(floor_dps, math.degrees(turn)))


def turn_radius_m(speed_mps: float, bank_rad: float) -> float:
    """The radius of a level coordinated turn at ``speed_mps`` and ``bank_rad``.

    r = V^2 / (g tan(phi)): the lift's horizontal part, m g tan(phi), is the
    centripetal force m V^2 / r.
    """
    return float(speed_mps) ** 2 / (G0_MPS2 * math.tan(float(bank_rad)))


def ground_speed_mps(airspeed_mps: float, wind_ne_mps, course_rad) -> np.ndarray:
    """Ground speed on a course in a steady wind, the aircraft crabbing into it.

    The wind's component across the course is cancelled by the crab; along the
    course the air's and the wind's components add:
    ``Vg = w . t + sqrt(Va^2 - (w x t)^2)`` (the cross term capped at Va).

    Parameters
    ----------
    airspeed_mps : float
    wind_ne_mps : (2,) array
        The wind (north, east), toward which the air moves.
    course_rad : float or array
        Ground track angles, rad clockwise from north.

    Returns
    -------
    array
        Ground speeds, m/s (>= 0).
    """
    chi = np.asarray(course_rad, dtype=float)
    wn, we = float(wind_ne_mps[0]), float(wind_ne_mps[1])
    along = wn * np.cos(chi) + we * np.sin(chi)
    across = -wn * np.sin(chi) + we * np.cos(chi)
    air = np.sqrt(np.maximum(airspeed_mps ** 2 - across ** 2, 0.0))
    return np.maximum(along + air, 0.0)


def max_ground_speed_mps(airspeed_mps: float, wind_ne_mps, chi_from: float,
                         turn_rad: float, samples: int = 33) -> float:
    """The largest ground speed over the courses a turn sweeps.

    Parameters
    ----------
    airspeed_mps : float
    wind_ne_mps : (2,) array
    chi_from : float
        The course the turn starts on, rad.
    turn_rad : float
        The signed turn, rad (+ right).  A whole circle: 2 pi.
    samples : int
        Courses sampled over the turn.

    Returns
    -------
    float
    """
    chi = chi_from + np.linspace(0.0, turn_rad, samples)
    return float(np.max(ground_speed_mps(airspeed_mps, wind_ne_mps, chi)))


def rotate(v, angle_rad: float) -> np.ndarray:
    """A (north, east) vector turned by ``angle_rad`` (+ clockwise seen from above)."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])


def turn_around(p, course_rad: float, turn_rad: float, radius_m: float) -> Arc:
    """The arc that turns from ``course_rad`` at point ``p`` by ``turn_rad`` (+ right).

    Tangent to the course at ``p``, of ``radius_m``, turning the way the sign of
    ``turn_rad`` says; it ends where the direction of travel is the new course.
    """
    side = 1 if turn_rad >= 0 else -1
    n = np.array([-math.sin(course_rad), math.cos(course_rad)])   # right of the course
    center = np.asarray(p, dtype=float) + side * radius_m * n
    end = center + rotate(-side * radius_m * n, turn_rad)
    return Arc(center, radius_m, side, np.asarray(p, dtype=float), end)


#: the angle a turn onto a track behind the aircraft intercepts it at, rad (the
#: textbook 45 deg intercept)
INTERCEPT_RAD = math.radians(45.0)


def turn_onto(p, course_rad: float, track: Line, radius_m: float,
              intercept_rad: float = INTERCEPT_RAD) -> tuple:
    """How an aircraft at ``p`` on ``course_rad`` joins a track far off its course.

    A reversal at a fly-over waypoint, or a track that starts where the aircraft is
    and points behind it: turning onto the track's direction alone ends two radii off
    the track (a reversal), which then takes kilometres to capture.  Instead: turn
    the short way round at ``radius_m`` past the track's direction by
    ``intercept_rad``, fly straight to the track, and turn onto it (a fly-by of the
    intercept angle).  Where the intercept meets the track too soon for its turn (or
    never), the plain turn onto the track's direction.

    Parameters
    ----------
    p : (2,) array
        The aircraft (on, or near, the track's line).
    course_rad : float
        Its ground track.
    track : Line
    radius_m : float
    intercept_rad : float

    Returns
    -------
    tuple of Line and Arc
        The primitives from ``p`` to the track, in flying order (the track itself not
        included).
    """
    p = np.asarray(p, dtype=float)
    turn = wrap_angle(track.course - course_rad)
    side = 1 if turn >= 0 else -1
    arc1 = turn_around(p, course_rad, side * (abs(turn) + intercept_rad), radius_m)
    u = direction(course_rad + side * (abs(turn) + intercept_rad))
    # arc1.end + lam u = track.a + tau t
    M = np.column_stack([u, -track.t])
    if abs(np.linalg.det(M)) > 1e-9:
        lam, _tau = np.linalg.solve(M, track.a - arc1.end)
        cross = arc1.end + lam * u
        d = radius_m * math.tan(intercept_rad / 2.0)
        if lam > d + 1.0:
            join = Line(cross, cross + track.t * max(track.length, 10.0 * d))
            corner = fly_by(Line(arc1.end, cross), join, radius_m, math.pi, max_share=1.0)
            if corner.arc is not None:
                return (arc1, Line(arc1.end, corner.arc.start), corner.arc)
    return (turn_around(p, course_rad, turn, radius_m),)


def s_turn_onto(p, course_rad: float, track: Line, radius_m: float) -> tuple:
    """Two turns of ``radius_m`` from ``p`` on ``course_rad`` onto ``track``'s line.

    The short way round past the track's direction by theta, then back by theta, the
    second turn ending tangent to the track: theta is found by bisection on the
    second turn's end's cross-track error (0 to 150 deg).  The tightest join of a
    track that starts where the aircraft is but points elsewhere: a plain turn onto
    the track's direction ends off it (R (1 - cos turn): 71 m for 33 deg at 443 m),
    and the capture from there took more than the 1000 m the floors give.

    Returns
    -------
    tuple of Arc
        (first turn, second turn), or () when no theta joins the track ahead of ``p``.
    """
    p = np.asarray(p, dtype=float)
    turn = wrap_angle(track.course - course_rad)
    side = 1 if turn >= 0 else -1

    def arcs(theta):
        a1 = turn_around(p, course_rad, side * (abs(turn) + theta), radius_m)
        a2 = turn_around(a1.end, course_rad + side * (abs(turn) + theta), -side * theta,
                         radius_m)
        return a1, a2

    def offset(theta):
        return float(track.xtrack(arcs(theta)[1].end[None, :])[0])

    grid = np.radians(np.linspace(1.0, 150.0, 60))
    vals = [offset(t) for t in grid]
    for k in range(len(grid) - 1):
        if vals[k] == 0.0 or vals[k] * vals[k + 1] < 0.0:
            lo, hi = grid[k], grid[k + 1]
            for _ in range(40):
                mid = 0.5 * (lo + hi)
                if offset(lo) * offset(mid) <= 0.0:
                    hi = mid
                else:
                    lo = mid
            a1, a2 = arcs(0.5 * (lo + hi))
            if float(track.along(a2.end[None, :])[0]) > float(track.along(p[None, :])[0]):
                return (a1, a2)
            return ()
    return ()


#: a fly-over's turn begins this share of its radius past the waypoint
#: (:class:`Corner`): the controller rolls into a turn it sees ahead before the turn
#: begins; begun at the waypoint, the roll-in cut inside it, the aircraft never got to
#: the point, and flew on along its perpendicular (measured on
#: missions/routes/out-and-back.yaml)
FLY_OVER_ROLL_SHARE = 0.5
#: a turn within this of the fly-by limit is flown by (a route whose points are
#: written to the metre makes 120.0007 deg of an equilateral triangle's 120), rad
TURN_SLACK_RAD = 1e-3


@dataclass(frozen=True, eq=False)
class Corner:
    """How a goto leg turns onto the next goto's track at its point.

    Attributes
    ----------
    turn_rad : float
        The signed change of course (+ right), rad, in (-pi, pi].
    anticipation_m : float
        How far before the waypoint, along the incoming track, the turn begins (the
        leg ends there); 0 for a fly-over (a turn sharper than the fly-by limit).
    arc : Arc or None
        The fly-by turn, tangent to both tracks; None for a fly-over or a straight on.
    turnaround : tuple
        A fly-over's turn onto the next track: a straight :data:`FLY_OVER_ROLL_SHARE`
        of the turn radius past the waypoint (the roll into the turn, which the controller begins
        ahead of it, is over by the point), then :func:`turn_onto`: the short way
        round and past the track's direction, a straight intercept, a turn onto the
        track; empty for a fly-by or a straight on.
    """

    turn_rad: float
    anticipation_m: float
    arc: Arc | None
    turnaround: tuple = ()


def fly_by(track_in: Line, track_out: Line, radius_m: float, max_turn_rad: float,
           max_share: float = 0.5, max_anticipation_m: float = math.inf) -> Corner:
    """The fly-by turn from one track onto the next at their common point.

    The turn is the arc of ``radius_m`` tangent to both tracks: it begins
    ``d = R tan(|turn| / 2)`` before the waypoint and ends ``d`` after it, so a turn
    flown at that radius joins the next track without flying over the point and past
    the track.  ``d`` is at most ``max_share`` of either track's length (the radius
    then shrinks to fit: a short track cannot hold a wide turn at both ends).  A turn
    sharper than ``max_turn_rad`` (a reversal: ``d`` grows without bound) is a
    fly-over: the leg ends at the waypoint and the next track is captured from there.

    Parameters
    ----------
    track_in, track_out : Line
        ``track_in.b`` is where ``track_out`` begins.
    radius_m : float
        The turn radius over the ground.
    max_turn_rad : float
        The sharpest turn flown by.
    max_share : float
        The largest part of either track the turn may take.
    max_anticipation_m : float
        The farthest before the waypoint the turn may begin (the radius shrinks to
        fit, as for a short track).

    Returns
    -------
    Corner
    """
    turn = wrap_angle(track_out.course - track_in.course)
    if abs(turn) < 1e-6:
        return Corner(turn, 0.0, None)
    if abs(turn) > max_turn_rad + TURN_SLACK_RAD:
        # (the roll-in stub as a share of the turn radius: R / 4 is 2.3-3.3 s of
        # flight at 25-30 deg of bank and 40-60 m/s, as long as the roll into it takes)
        stub = Line(track_in.b, track_in.b + track_in.t * FLY_OVER_ROLL_SHARE * radius_m)
        return Corner(turn, 0.0, None, (stub,) + turn_onto(stub.b, track_in.course,
                                                           track_out, radius_m))
    half = math.tan(abs(turn) / 2.0)
    d = min(radius_m * half, max_share * track_in.length, max_share * track_out.length,
            max_anticipation_m)
    radius = d / half
    side = 1 if turn > 0 else -1
    start = track_in.b - d * track_in.t
    end = track_out.a + d * track_out.t
    center = start + side * radius * track_in.n
    return Corner(turn, d, Arc(center, radius, side, start, end))
