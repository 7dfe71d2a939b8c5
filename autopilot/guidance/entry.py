"""How an aircraft anywhere, on any course, joins a loiter circle in its direction.

A loiter circle C of radius R flown in direction s (+1 right, clockwise seen from
above; -1 left) is joined from a point p on a ground course chi by a path of turns
of radius r <= R (the turn the aircraft can fly) and straight lines, each joining the
next tangentially, the last one meeting the circle tangentially in its direction
(:func:`loiter_entry`).  The candidates:

* **same direction first**: the turn circle ``O1 = p + r s n(chi)`` (n the right
  normal of the course).  Two circles flown the same way have an outer common
  tangent when ``|O1 - C| >= R - r``: along a line of direction gamma both lie on its
  side s, their centres ``T + r s n(gamma)`` and ``T' + R s n(gamma)``, so
  ``(C - O1) . n(gamma) = (R - r) s``; with ``C - O1 = d (cos beta, sin beta)`` that
  is ``d sin(beta - gamma) = (R - r) s``:

      gamma = beta - asin((R - r) s / d),   the line's length d cos(beta - gamma).

  The path: the arc on O1 from p to ``T1 = O1 - r s n(gamma)``, the line to
  ``T2 = C - R s n(gamma)``, the circle.  When ``|O1 - C| < R - r`` (the turn circle
  nested inside the loiter's) no such line exists: the aircraft flies straight on
  until ``|O1(t) - C| = R - r`` (O1 moving with it), then turns on O1 to the point
  where the two circles touch, ``C + R (O1 - C) / |O1 - C|``: internally tangent
  circles flown the same way share the velocity there.
* **opposite direction first**: the turn circle ``O2 = p - r s n(chi)`` flown -s, and
  the inner common tangent (O2 on the line's side -s, C on side s): ``gamma = beta -
  asin((R + r) s / d)``, which exists when ``|O2 - C| >= R + r``.

The shorter path is flown.  Arcs are split into pieces of at most
:data:`MAX_PIECE_DEG` (a partial :class:`~autopilot.guidance.primitives.Arc` is passed
by a half-plane test past its end's radial, ambiguous once it sweeps 180 deg).
:func:`entry_defects` checks a path of primitives against these rules (the tests
and ``tools/loiter_capture.py`` use it).
"""

from __future__ import annotations

import math

import numpy as np

from autopilot.guidance.primitives import Arc, Line, bearing, direction

#: the largest sweep of one arc piece of an entry, deg
MAX_PIECE_DEG = 120.0
#: a turn or line shorter than this is left out of the entry (its ends within this of
#: each other: the checks of :func:`entry_defects` hold to 0.5 m), m
MIN_PIECE_M = 0.05


def _right(chi: float) -> np.ndarray:
    """The unit normal right of a course (north, east)."""
    return np.array([-math.sin(chi), math.cos(chi)])


def _angle(v) -> float:
    return math.atan2(float(v[1]), float(v[0]))


def arc_pieces(center, radius: float, turn: int, start, sweep_rad: float) -> list:
    """The arc from ``start`` about ``center`` sweeping ``sweep_rad`` (>= 0) in ``turn``
    direction, as pieces of at most :data:`MAX_PIECE_DEG` each; [] when shorter than
    :data:`MIN_PIECE_M`."""
    center = np.asarray(center, dtype=float)
    if sweep_rad * radius < MIN_PIECE_M:
        return []
    n = max(1, math.ceil(sweep_rad / math.radians(MAX_PIECE_DEG) - 1e-9))
    a0 = _angle(np.asarray(start, dtype=float) - center)
    pts = [center + radius * direction(a0 + turn * sweep_rad * k / n) for k in range(n + 1)]
    pts[0] = np.asarray(start, dtype=float)
    return [Arc(center, radius, turn, pts[k], pts[k + 1]) for k in range(n)]


def _sweep(center, turn: int, a, b) -> float:
    """The angle from ``a`` to ``b`` about ``center`` in ``turn`` direction, [0, 2 pi);
    a sweep within a millimetre-scale tolerance of a whole turn is 0."""
    s = (turn * (_angle(np.asarray(b) - center) - _angle(np.asarray(a) - center))) \
        % (2.0 * math.pi)
    return 0.0 if s > 2.0 * math.pi - 1e-6 else s


def _line(a, b) -> list:
    return [Line(a, b)] if math.hypot(*(np.asarray(b) - np.asarray(a))) >= MIN_PIECE_M \
        else []


def _tangent_entry(p, o, r: float, first: int, circle: Arc) -> tuple | None:
    """Arc on ``o`` (direction ``first``), the common tangent, then ``circle``: (the
    primitives, their length), or None when the tangent does not exist."""
    c, big, s = circle.center, circle.radius, circle.turn
    k = (big - r) * s if first == s else (big + r) * s
    v = c - o
    d = math.hypot(*v)
    if d < 1e-9 or abs(k) > d + 1e-9:
        return None
    beta = _angle(v)
    gamma = beta - math.asin(max(-1.0, min(1.0, k / d)))
    t1 = o - r * first * _right(gamma)
    t2 = c - big * s * _right(gamma)
    sweep = _sweep(o, first, p, t1)
    prims = arc_pieces(o, r, first, p, sweep) + _line(t1, t2)
    return tuple(prims), sweep * r + math.hypot(*(t2 - t1))


def _nested_entry(p, chi: float, o, r: float, circle: Arc) -> tuple:
    """Straight on until the turn circle ``o`` (moving with the aircraft) is internally
    tangent-able, ``|o(t) - C| = R - r``, then the turn onto the touching point."""
    c, big, s = circle.center, circle.radius, circle.turn
    u = direction(chi)
    w = o - c
    wu = float(w @ u)
    t = -wu + math.sqrt(max(wu * wu - float(w @ w) + (big - r) ** 2, 0.0))
    o_t, p_t = o + t * u, p + t * u
    touch = c + big * (o_t - c) / max(math.hypot(*(o_t - c)), 1e-9)
    sweep = _sweep(o_t, s, p_t, touch)
    prims = _line(p, p_t) + arc_pieces(o_t, r, s, p_t, sweep)
    return tuple(prims), t + sweep * r


def entry_candidates(p, chi: float, r: float, circle: Arc) -> dict:
    """Every entry that exists: {"same" or "nested", "opposite": (primitives, length)}.

    Parameters
    ----------
    p : (2,) array
        The aircraft (north, east), m.
    chi : float
        Its ground course, rad.
    r : float
        The turn radius the entry flies, m (capped at the circle's radius).
    circle : Arc
        The loiter circle (whole).

    Returns
    -------
    dict
    """
    p = np.asarray(p, dtype=float)
    r = min(float(r), float(circle.radius))
    s = circle.turn
    o1 = p + r * s * _right(chi)
    out = {}
    if math.hypot(*(o1 - circle.center)) >= circle.radius - r:
        same = _tangent_entry(p, o1, r, s, circle)
        if same is not None:
            out["same"] = same
    else:
        out["nested"] = _nested_entry(p, chi, o1, r, circle)
    opposite = _tangent_entry(p, p - r * s * _right(chi), r, -s, circle)
    if opposite is not None:
        out["opposite"] = opposite
    return out


def loiter_entry(p, chi: float, r: float, circle: Arc, prefer: str | None = None) -> tuple:
    """The shortest entry from ``p`` on course ``chi`` onto ``circle`` in its direction.

    Parameters
    ----------
    p : (2,) array
        The aircraft (north, east), m.
    chi : float
        Its ground course, rad.
    r : float
        The turn radius at the leg's bank limit in the wind, m (at most R is flown).
    circle : Arc
        The loiter circle (whole).
    prefer : str, optional
        "same" or "opposite": the first turn's sense to keep when that entry exists
        and is at most a turn radius longer (a plan made again in a new wind estimate
        does not reverse the turn the aircraft is already in).

    Returns
    -------
    tuple
        The primitives (:class:`Line`, :class:`Arc` pieces) from ``p`` to the circle,
        the circle itself not included; () when the aircraft is on it already.
    """
    cands = entry_candidates(p, chi, r, circle)
    if not cands:
        return ()
    best = min(cands, key=lambda k: cands[k][1])
    if prefer is not None:
        keep = [k for k in cands if (k == "opposite") == (prefer == "opposite")]
        if keep and cands[keep[0]][1] <= cands[best][1] + min(r, circle.radius):
            best = keep[0]
    return cands[best][0]


def first_turn(entry: tuple, circle: Arc) -> str | None:
    """"same" or "opposite": the sense of an entry's first turn against the circle's."""
    for prim in entry:
        if isinstance(prim, Arc):
            return "same" if prim.turn == circle.turn else "opposite"
    return None


def _ends(prim):
    """(start point, start unit tangent, end point, end unit tangent) of a primitive."""
    if isinstance(prim, Line):
        return prim.a, prim.t, prim.b, prim.t
    t0 = prim.tangent(prim.start[None, :])[0]
    t1 = prim.tangent(prim.end[None, :])[0]
    return prim.start, t0, prim.end, t1


def entry_defects(p, chi: float, entry: tuple, circle: Arc, tol_m: float = 0.5,
                  tol_deg: float = 0.5) -> list:
    """What is wrong with an entry path, as sentences ([] when nothing is).

    Checked: it starts at ``p`` on course ``chi``; every partial arc's ends are on
    its circle and it sweeps at most :data:`MAX_PIECE_DEG`; each primitive begins
    where the one before ends, in the same direction; the last ends on the loiter
    circle in its direction (its tangent there the circle's).
    """
    out = []
    u = direction(chi)
    pos, tan = np.asarray(p, dtype=float), u
    for i, prim in enumerate(entry):
        a, ta, b, tb = _ends(prim)
        if isinstance(prim, Arc):
            for q in (a, b):
                if abs(math.hypot(*(q - prim.center)) - prim.radius) > tol_m:
                    out.append(f"primitive {i}: an end off its circle")
            if _sweep(prim.center, prim.turn, a, b) > math.radians(MAX_PIECE_DEG) + 1e-6:
                out.append(f"primitive {i}: sweeps more than {MAX_PIECE_DEG:g} deg")
        if math.hypot(*(a - pos)) > tol_m:
            out.append(f"primitive {i}: starts {math.hypot(*(a - pos)):.1f} m from the "
                       "end before it")
        if abs(math.degrees(math.remainder(bearing(ta) - bearing(tan), 2 * math.pi))) \
                > tol_deg:
            out.append(f"primitive {i}: starts off the direction before it")
        pos, tan = b, tb
    if abs(math.hypot(*(pos - circle.center)) - circle.radius) > tol_m:
        out.append(f"the entry ends {math.hypot(*(pos - circle.center)) - circle.radius:.1f}"
                   " m off the circle")
    t_c = circle.tangent(pos[None, :])[0]
    if abs(math.degrees(math.remainder(bearing(t_c) - bearing(tan), 2 * math.pi))) > tol_deg:
        out.append("the entry meets the circle off its direction")
    return out


__all__ = ["MAX_PIECE_DEG", "MIN_PIECE_M", "arc_pieces", "entry_candidates",
           "entry_defects", "first_turn", "loiter_entry"]
