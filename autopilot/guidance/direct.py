"""Direct to a point: the turn toward it at a given radius, then the line to it.

The shortest way from an aircraft at ``p`` on course ``chi`` to a point ``b`` that
does not lie ahead (a Dubins "CS" path): a turn of radius ``R`` tangent to the course,
on the side of the point, until the course points at ``b``, then straight to it.  The
departure point ``T`` is where the line to ``b`` is tangent to the turn's circle in
its direction of travel: with the circle's centre ``c``, ``d = |b - c|`` and ``beta``
the bearing of ``b`` from ``c``, ``T`` lies at the angle ``beta - side acos(R / d)``
about ``c``.  A point inside that circle (nearer than a turn to the side it lies on)
is reached by turning the other way; a point inside both circles (close beside the
aircraft) by flying straight on first until it is outside one of them.

Arcs are split as a loiter's entry splits them
(:func:`autopilot.guidance.entry.arc_pieces`): a primitive's end is a half-plane test
(:meth:`autopilot.guidance.primitives.Arc.passed`), which an arc sweeping past 180 deg
would pass before it got there.
"""

from __future__ import annotations

import math

import numpy as np

from autopilot.guidance.entry import arc_pieces
from autopilot.guidance.primitives import Line, direction

#: a point counts as outside a turn circle beyond this many radii from its centre
OUTSIDE_RATIO = 1.02


def _via(p, course_rad: float, b, radius_m: float, side: int):
    """(arcs, departure point) turning ``side`` toward ``b``; None when ``b`` lies inside
    that turn's circle."""
    c = p + side * radius_m * direction(course_rad + 0.5 * math.pi)   # right of it
    v = b - c
    d = float(np.hypot(*v))
    if d <= OUTSIDE_RATIO * radius_m:
        return None
    theta_t = math.atan2(v[1], v[0]) - side * math.acos(radius_m / d)
    d0 = p - c
    theta_p = math.atan2(d0[1], d0[0])
    sweep = (side * (theta_t - theta_p)) % (2.0 * math.pi)
    t = c + radius_m * direction(theta_t)
    return tuple(arc_pieces(c, radius_m, side, p, sweep)), t


def direct_to(p, course_rad: float, b, radius_m: float, lead_m: float = 0.0) -> tuple:
    """The turn toward ``b`` and the point it leaves the turn at.

    Parameters
    ----------
    p : (2,) array
        The aircraft, north and east, m.
    course_rad : float
        Its ground track.
    b : (2,) array
        The point to fly to.
    radius_m : float
        The turn radius.
    lead_m : float
        A straight piece along the course before the turn (the roll into it: a turn
        begun where the aircraft is, wings level, is one it is late on from the start),
        unless the point lies ahead farther than that.

    Returns
    -------
    entry : tuple of Line and Arc
        What comes before the line to ``b``, in flying order: the turn's arcs (a
        straight piece first when ``b`` is inside both turn circles); empty when ``b``
        is straight ahead.
    departure : (2,) array
        Where the line to ``b`` begins.
    """
    p, b = np.asarray(p, dtype=float), np.asarray(b, dtype=float)
    if lead_m > 0.0 and float((b - p) @ direction(course_rad)) < lead_m:
        q = p + lead_m * direction(course_rad)
        entry, t = direct_to(q, course_rad, b, radius_m)
        return (Line(p, q),) + tuple(e for e in entry if not isinstance(e, Line)
                                     or e.length > 1.0), t
    v = b - p
    bearing = math.atan2(v[1], v[0])
    turn = math.remainder(bearing - course_rad, 2.0 * math.pi)
    side = 1 if turn >= 0 else -1
    for s in (side, -side):
        got = _via(p, course_rad, b, radius_m, s)
        if got is not None:
            return got
    # beside the aircraft, inside both circles: straight on until it is outside one
    u = direction(course_rad)
    step = 0.25 * radius_m
    for k in range(1, 17):
        q = p + k * step * u
        got = _via(q, course_rad, b, radius_m, side)
        if got is not None:
            arcs, t = got
            return (Line(p, q),) + arcs, t
    return (), p


__all__ = ["direct_to"]
