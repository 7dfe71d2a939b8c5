"""Direct to a point (autopilot/guidance/direct.py): the turn toward it, then the line.

Every path from random starts must be flyable: it begins at the aircraft on its
course, each piece joins the next in position and direction, no arc sweeps more than
120 deg, and it leaves its last turn heading straight at the point.  The checker is
also fed paths that must fail (a tangent on the wrong side, a gap).
"""

import math

import numpy as np
import pytest

from autopilot.guidance.direct import direct_to
from autopilot.guidance.primitives import Arc, Line, direction


def _ends(prim):
    """(start, end, direction at start, direction at end) of a primitive."""
    if isinstance(prim, Line):
        return prim.a, prim.b, prim.t, prim.t
    t0 = prim.tangent(prim.start[None, :])[0]
    t1 = prim.tangent(prim.end[None, :])[0]
    return prim.start, prim.end, t0, t1


def defects(p, chi, b, entry, departure, tol=1e-6) -> list:
    """What is wrong with a direct-to path (empty: flyable)."""
    out = []
    pos, head = np.asarray(p, float), direction(chi)
    for k, prim in enumerate(entry):
        a, e, t0, t1 = _ends(prim)
        if np.hypot(*(a - pos)) > 1e-3:
            out.append(f"piece {k} starts {np.hypot(*(a - pos)):.3f} m off")
        if float(t0 @ head) < 1 - tol:
            out.append(f"piece {k} kinks by {math.degrees(math.acos(min(1, t0 @ head))):.2f}")
        if isinstance(prim, Arc):
            a0 = math.atan2(*(prim.start - prim.center)[::-1])
            a1 = math.atan2(*(prim.end - prim.center)[::-1])
            if (prim.turn * (a1 - a0)) % (2 * math.pi) > math.radians(120.0) + 1e-9:
                out.append(f"arc {k} sweeps more than 120 deg")
        pos, head = e, t1
    if np.hypot(*(np.asarray(departure) - pos)) > 1e-3:
        out.append("the line does not start where the turn ends")
    to_b = np.asarray(b, float) - pos
    if np.hypot(*to_b) > 1.0 and float(head @ to_b) / np.hypot(*to_b) < 1 - 1e-6:
        out.append("the turn does not end heading at the point")
    return out


@pytest.mark.parametrize("seed", range(4))
def test_every_direct_path_is_flyable(seed):
    rng = np.random.default_rng(seed)
    for _ in range(500):
        p = rng.uniform(-2000, 2000, 2)
        chi = rng.uniform(-math.pi, math.pi)
        b = p + rng.uniform(50, 5000) * direction(rng.uniform(-math.pi, math.pi))
        r = rng.uniform(200, 1500)
        entry, t = direct_to(p, chi, b, r, lead_m=rng.choice([0.0, 135.0]))
        assert defects(p, chi, b, entry, t) == [], (p, chi, b, r)


def test_a_point_behind_is_reached_by_turning_toward_it():
    entry, t = direct_to((0, 0), 0.0, (-2000, 100), 500.0)       # behind, a bit right
    arcs = [e for e in entry if isinstance(e, Arc)]
    assert arcs and all(a.turn == 1 for a in arcs)             # turns right, the short way
    assert t[0] < 0 and abs(math.atan2(*(np.array([-2000, 100]) - t)[::-1])) > 2.5


def test_a_point_inside_both_turn_circles_is_flown_on_to_first():
    # 40 m behind: within 1.02 radii of both turn centres, (0, +-500)
    entry, t = direct_to((0, 0), 0.0, (-40, 0), 500.0)
    assert isinstance(entry[0], Line) and entry[0].length > 0
    assert defects((0, 0), 0.0, (-40, 0), entry, t) == []


def test_the_checker_catches_a_tangent_on_the_wrong_side_and_a_gap():
    p, chi, b = np.zeros(2), 0.0, np.array([-2000.0, 100.0])
    entry, t = direct_to(p, chi, b, 500.0)
    wrong = tuple(Arc(a.center, a.radius, -a.turn, a.start, a.end) for a in entry)
    assert any("kinks" in d or "heading" in d for d in defects(p, chi, b, wrong, t))
    gap = (Line(p + 5.0, p + 5.0 + direction(chi)),) + entry
    assert any("off" in d for d in defects(p, chi, b, gap, t))
