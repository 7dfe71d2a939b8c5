"""Each loiter entry's line is the common tangent on the side its construction names.

``autopilot.guidance.entry``: the same-direction entry's line is an *outer* tangent of
its turn circle and the loiter circle (both on the line's side s), the opposite
entry's an *inner* one (the turn circle on side -s, the loiter circle on side s).  A
line on the wrong side still starts and ends on the two circles, so it is checked
here by where the two centres lie from it, computed by hand, over random starts.
"""

import math

import numpy as np
import pytest

from autopilot.guidance.entry import entry_candidates
from autopilot.guidance.primitives import Arc, Line


def _right(chi):
    return np.array([-math.sin(chi), math.cos(chi)])


def _line_and_turn(entry):
    lines = [e for e in entry if isinstance(e, Line)]
    arcs = [e for e in entry if isinstance(e, Arc)]
    return (lines[0] if lines else None), (arcs[0] if arcs else None)


def test_the_opposite_entry_line_is_the_inner_tangent_by_hand():
    """A right-hand circle of 600 m at the origin; the aircraft 1800 m north heading
    west (its right-turn circle would be the same direction): the opposite entry
    turns left on O2 = p - r n(chi) and leaves it on gamma = beta - asin((R + r) / d)
    with O2 left of the line by r and the circle's centre right of it by R."""
    circle = Arc([0.0, 0.0], 600.0, 1)
    p, chi, r = np.array([1800.0, 0.0]), math.radians(270.0), 443.0
    entry, length = entry_candidates(p, chi, r, circle)["opposite"]
    line, turn = _line_and_turn(entry)
    o2 = p - r * _right(chi)
    assert turn.turn == -1 and np.allclose(turn.center, o2, atol=1e-9)
    v = circle.center - o2
    d, beta = math.hypot(*v), math.atan2(v[1], v[0])
    gamma = beta - math.asin((600.0 + r) / d)
    assert math.degrees(math.remainder(line.course - gamma, 2 * math.pi)) == \
        pytest.approx(0.0, abs=1e-9)
    assert line.xtrack(o2[None])[0] == pytest.approx(-r, abs=1e-6)        # left
    assert line.xtrack(circle.center[None])[0] == pytest.approx(600.0, abs=1e-6)
    assert line.length == pytest.approx(d * math.cos(beta - gamma), abs=1e-6)
    assert np.allclose(line.b, -600.0 * _right(gamma), atol=1e-6)      # T2 = C - R n


@pytest.mark.parametrize("turn", (1, -1))
def test_every_entry_line_has_the_centres_on_its_constructions_sides(turn):
    """Over 2000 random starts: the line's cross-track of the loiter centre is
    +s R (s the circle's direction: right of the line for a right-hand circle), and of
    the first turn's centre +s r on the same-direction entry, -s r on the opposite
    one; the first turn's direction is s and -s, its centre a turn radius to that
    side of the aircraft."""
    rng = np.random.default_rng(11)
    seen = {"same": 0, "opposite": 0}
    for _ in range(2000):
        big = rng.uniform(450.0, 2000.0)
        r = rng.uniform(100.0, big)
        circle = Arc(rng.uniform(-3000, 3000, 2), big, turn)
        p, chi = rng.uniform(-4000, 4000, 2), rng.uniform(-math.pi, math.pi)
        for kind, (entry, _) in entry_candidates(p, chi, r, circle).items():
            if kind == "nested":
                continue
            line, arc = _line_and_turn(entry)
            if line is None or arc is None:
                continue                  # the turn or the line too short to fly
            side = turn if kind == "same" else -turn
            assert arc.turn == side, (kind, p, chi)
            # the turn circle beside the aircraft on the turn's side
            assert np.allclose(arc.center, p + side * arc.radius * _right(chi), atol=1e-6)
            assert line.xtrack(circle.center[None])[0] == pytest.approx(turn * big, abs=1e-5)
            assert line.xtrack(arc.center[None])[0] == pytest.approx(side * arc.radius,
                                                                     abs=1e-5)
            seen[kind] += 1
    assert min(seen.values()) > 500, seen
