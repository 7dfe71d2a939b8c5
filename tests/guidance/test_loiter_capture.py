"""Joining a loiter circle from anywhere, on any course, both ways, in wind.

The entry's geometry (:mod:`autopilot.guidance.entry`: every primitive joins the next with
continuous position and direction, the last meets the circle in its direction, on
both branches: nested and outside) and its checker fed entries built wrongly; the
route leg's use of it (the controller's first-unpassed-primitive rule and the
sequencer's pruning follow the entry onto the circle; the capture needs the circle's
direction; the turns count from the capture); and short real flights of the hardest
cases of ``tools/loiter_capture.py``'s matrix, flown through the same code.
"""

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from autopilot.core.states import PSI, VT, XN, YE
from autopilot.guidance.entry import (
    MAX_PIECE_DEG,
    arc_pieces,
    entry_candidates,
    entry_defects,
    loiter_entry,
)
from autopilot.guidance.primitives import Arc, Line, direction
from autopilot.mission import load_mission
from autopilot.mission.routing import CAPTURE_M, RouteLeg

TOOL = Path(__file__).resolve().parents[2] / "tools" / "loiter_capture.py"


def _tool():
    spec = importlib.util.spec_from_file_location("loiter_capture", TOOL)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _right(chi):
    return np.array([-math.sin(chi), math.cos(chi)])


# -- the geometry -------------------------------------------------------------------

def test_every_entry_from_random_starts_joins_tangentially_and_ends_on_the_circle():
    rng = np.random.default_rng(7)
    kinds = {}
    for _ in range(3000):
        big = rng.uniform(450.0, 2000.0)
        r = rng.uniform(100.0, big)
        circle = Arc(rng.uniform(-3000, 3000, 2), big, int(rng.choice([-1, 1])))
        p, chi = rng.uniform(-4000, 4000, 2), rng.uniform(-math.pi, math.pi)
        for kind, (entry, length) in entry_candidates(p, chi, r, circle).items():
            kinds[kind] = kinds.get(kind, 0) + 1
            assert entry_defects(p, chi, entry, circle) == [], (kind, p, chi, r, circle)
            # the path is one with the circle: the circle follows the last primitive
            assert length >= 0.0
    assert set(kinds) == {"same", "nested", "opposite"}           # every branch met
    assert kinds["nested"] > 50                                   # measured 78


def test_the_same_direction_line_is_the_outer_tangent_gamma_beta_minus_asin():
    circle = Arc([0.0, 0.0], 600.0, 1)
    p, chi, r = np.array([1800.0, 0.0]), math.radians(90.0), 443.0   # 3R north, east
    entry, _ = entry_candidates(p, chi, r, circle)["same"]
    line = [e for e in entry if isinstance(e, Line)][0]
    o1 = p + r * _right(chi)
    v = circle.center - o1
    d, beta = math.hypot(*v), math.atan2(v[1], v[0])
    gamma = beta - math.asin((600.0 - r) / d)
    assert math.degrees(math.remainder(line.course - gamma, 2 * math.pi)) == \
        pytest.approx(0.0, abs=1e-9)
    # both circles right of the line (a right-hand circle and a right turn)
    assert line.xtrack(circle.center[None])[0] == pytest.approx(600.0, abs=1e-6)
    assert line.xtrack(o1[None])[0] == pytest.approx(r, abs=1e-6)
    assert line.length == pytest.approx(d * math.cos(beta - gamma), abs=1e-6)


def test_the_nested_branch_flies_straight_then_turns_onto_the_touching_point():
    circle = Arc([0.0, 0.0], 1500.0, -1)                  # a wide left-hand circle
    p, chi, r = np.array([100.0, 0.0]), math.radians(180.0), 443.0   # near the centre
    cands = entry_candidates(p, chi, r, circle)
    assert "nested" in cands and "same" not in cands
    entry, _ = cands["nested"]
    assert isinstance(entry[0], Line) and all(isinstance(e, Arc) for e in entry[1:])
    o = entry[1].center
    assert math.hypot(*o) == pytest.approx(1500.0 - r, abs=1e-6)   # internally tangent
    assert all(e.turn == -1 for e in entry[1:])                     # the circle's way
    assert entry_defects(p, chi, entry, circle) == []


def test_arcs_are_split_into_pieces_of_at_most_120_deg():
    pieces = arc_pieces([0.0, 0.0], 400.0, 1, [400.0, 0.0], math.radians(300.0))
    assert len(pieces) == 3
    for a in pieces:
        sweep = (math.atan2(*(a.end[::-1])) - math.atan2(*(a.start[::-1]))) % (2 * math.pi)
        assert math.degrees(sweep) <= MAX_PIECE_DEG + 1e-9
        assert not a.passed(a.start[None])[0]             # each piece's gate is ahead
    assert arc_pieces([0.0, 0.0], 400.0, 1, [400.0, 0.0], 1e-5) == []


def test_the_checker_catches_entries_built_wrongly():
    circle = Arc([0.0, 0.0], 600.0, 1)
    p, chi, r = np.array([1800.0, 0.0]), math.radians(90.0), 443.0
    good, _ = entry_candidates(p, chi, r, circle)["same"]
    assert entry_defects(p, chi, good, circle) == []
    # the tangent on the wrong side: gamma = beta + asin(...) (a left-hand circle's)
    o1 = p + r * _right(chi)
    v = -o1
    d, beta = math.hypot(*v), math.atan2(v[1], v[0])
    gamma = beta + math.asin((600.0 - r) / d)
    t1, t2 = o1 - r * _right(gamma), -600.0 * _right(gamma)
    wrong = tuple(arc_pieces(o1, r, 1, p, (math.atan2(*(t1 - o1)[::-1])
                                          - math.atan2(*(p - o1)[::-1])) % (2 * math.pi))
                  ) + (Line(t1, t2),)
    assert any("circle" in m for m in entry_defects(p, chi, wrong, circle))
    # the right line, flown the wrong way round the circle's direction
    left = Arc([0.0, 0.0], 600.0, -1)
    assert "the entry meets the circle off its direction" in entry_defects(p, chi, good, left)
    # a gap, a kink, one arc sweeping 240 deg
    assert any("starts" in m for m in entry_defects(p + [30.0, 0.0], chi, good, circle))
    assert any("direction" in m for m in entry_defects(p, chi + 0.2, good, circle))
    away, _ = entry_candidates(p, 0.0, r, circle)["same"]    # heading away: a long turn
    arcs = [e for e in away if isinstance(e, Arc)]
    assert len(arcs) >= 2 and entry_defects(p, 0.0, away, circle) == []
    one = Arc(arcs[0].center, arcs[0].radius, 1, arcs[0].start, arcs[-1].end)
    assert any("sweeps" in m for m in entry_defects(p, 0.0, (one,) + away[len(arcs):],
                                                    circle))


def test_the_shorter_entry_is_flown_and_a_far_wrong_way_start_turns_toward_the_circle():
    circle = Arc([0.0, 0.0], 600.0, 1)
    p, r = np.array([1800.0, 0.0]), 443.0
    for chi_deg in (0.0, 45.0, 90.0, 180.0, 270.0):
        chi = math.radians(chi_deg)
        cands = entry_candidates(p, chi, r, circle)
        best = loiter_entry(p, chi, r, circle)
        shortest = min(cands.values(), key=lambda c: c[1])[0]
        assert [e.describe() for e in best] == [e.describe() for e in shortest]
    # on the circle, the right way: nothing to fly
    assert loiter_entry([0.0, 600.0], math.radians(180.0), r, circle) == ()


# -- the route leg ------------------------------------------------------------------

def _leg(tmp_path, center, direction_word="right", turns=None, wind=None):
    end = {"turns": turns} if turns else {"duration_s": 300}
    doc = {"mission": "entry", "sensors": "ideal",
           "initial": {"h_m": 1000, "vt_mps": 45, "psi_deg": 0},
           "legs": [{"name": "orbit", "loiter": {"north_m": float(center[0]),
                                                 "east_m": float(center[1]),
                                                 "radius_m": 600,
                                                 "direction": direction_word},
                     "setpoints": {"vt_mps": 45, "h_m": 1000}, "end": end}]}
    path = tmp_path / "m.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return load_mission(path)


def _x(p, psi_deg):
    x = np.zeros(12)
    x[VT], x[PSI], x[XN], x[YE] = 45.0, math.radians(psi_deg), p[0], p[1]
    return x


def test_a_wrong_way_start_on_the_circle_is_followed_onto_it_by_controller_and_sequencer(
        tmp_path):
    """On a right-hand circle heading west at its north point (the wrong way): the
    entry turns right, loops and meets the circle clockwise; an aircraft flying along
    it is measured against the primitive it is on (the path pruned as it goes: a
    piece's half-plane gate alone is not passed again once the loop comes round), and
    the pruning walks the path down to the circle alone."""
    mission = _leg(tmp_path, [-600.0, 0.0])
    leg = RouteLeg(mission, 0, 0.0, _x([0.0, 0.0], 270.0), None, np.zeros(2))
    prims = leg.path.primitives
    assert prims[-1] is leg.track and len(prims) >= 3
    assert entry_defects([0.0, 0.0], math.radians(270.0), prims[:-1], leg.track) == []
    assert prims[0].turn == 1                            # the first turn: the circle's way
    pts, owner = [], []
    for i, prim in enumerate(prims[:-1]):
        for f in np.linspace(0.05, 0.95, 7):
            if isinstance(prim, Line):
                pts.append(prim.a + f * (prim.b - prim.a))
            else:
                a0 = math.atan2(*(prim.start - prim.center)[::-1])
                a1 = math.atan2(*(prim.end - prim.center)[::-1])
                sweep = (prim.turn * (a1 - a0)) % (2 * math.pi)
                pts.append(prim.center + prim.radius * direction(a0 + prim.turn * f * sweep))
            owner.append(i)
    for q, i in zip(pts, owner, strict=True):   # the aircraft along it, the path pruned
        leg.update(_x(q, 0.0), np.zeros(2))
        now = leg.path.primitives
        assert now[int(leg.path.assign(q[None])[0])] is prims[i]
        assert now[-1] is leg.track
    last = prims[-2].b if isinstance(prims[-2], Line) else prims[-2].end
    a = math.atan2(last[1], last[0] + 600.0) + math.radians(3.0)   # 3 deg on, clockwise
    leg.update(_x(np.array([-600.0, 0.0]) + 600.0 * direction(a), 0.0), np.zeros(2))
    assert leg.path.primitives == (leg.track,)


def test_near_the_circle_on_its_course_the_circle_alone_is_flown(tmp_path):
    mission = _leg(tmp_path, [-600.0, 0.0])
    # 20 m inside, heading 10 deg into the circle: the entry would loop (2.5 km), the
    # circle's own errors turn the aircraft 10 deg
    leg = RouteLeg(mission, 0, 0.0, _x([-20.0, 0.0], 100.0), None, np.zeros(2))
    assert leg.path.primitives == (leg.track,)
    # on it, 9 deg outward (missions/routes/mixed.yaml's start): no 130 deg turn inside
    leg = RouteLeg(mission, 0, 0.0, _x([0.0, 0.0], 81.0), None, np.zeros(2))
    assert leg.path.primitives == (leg.track,)
    # on it the wrong way, or 400 m inside 100 deg off: an entry
    for p, psi in (([0.0, 0.0], 270.0), ([-400.0, 0.0], 190.0)):
        leg = RouteLeg(mission, 0, 0.0, _x(p, psi), None, np.zeros(2))
        assert len(leg.path.primitives) > 1


def test_the_capture_needs_the_circles_direction_and_the_turns_count_from_it(tmp_path):
    mission = _leg(tmp_path, [0.0, 0.0], turns=1)
    leg = RouteLeg(mission, 0, 0.0, _x([600.0, 0.0], 270.0), None, np.zeros(2))
    t = 0.0
    for a in np.radians(np.arange(0.0, -60.0, -1.0)):       # circling anticlockwise
        assert leg.ended(t, _x(600.0 * direction(a), 270.0)) is None
        t += 0.5
    assert leg.reached_at_s is None and leg.swept_rad == 0.0
    for k in range(6):        # across the circle outward, 45 deg off its clockwise way
        q = (595.0 + 3.0 * k) * direction(math.radians(-60.0)) + 3.0 * k * direction(
            math.radians(30.0))
        assert leg.ended(t, _x(q, 0.0)) is None
    assert leg.reached_at_s is None
    ends = []
    for a in np.radians(np.arange(-60.0, 400.0, 1.0)):      # then clockwise, on it
        ends.append(leg.ended(t, _x((600.0 + CAPTURE_M - 1.0) * direction(a), 0.0)))
        t += 0.5
    assert leg.reached_at_s == pytest.approx(30.5)           # the first clockwise step
    k = ends.index("turns")
    assert k == 361                                          # 360 deg after the capture


# -- real flights -------------------------------------------------------------------

@pytest.fixture(scope="module")
def tool():
    return _tool()


HARD = ["calm-right-circle-b090-ccw",      # on the circle, the wrong way
        "wind8-left-circle-b225-cw",       # on the circle, the wrong way, in wind
        "inside"]                          # 300 m inside, the wrong way, in wind


def _case(tool, name):
    if name != "inside":
        return [c for c in tool.cases() if c["name"] == name][0]
    base = [c for c in tool.cases() if c["name"] == "wind8-right-circle-b000-ccw"][0]
    t_cap = (300.0 + 1200.0) / 45.0 + 150.0
    return {**base, "name": "inside-wind8-right-b000-ccw", "distance_m": 300.0,
            "t_cap_s": t_cap, "duration_s": t_cap + 60.0}


@pytest.mark.slow
@pytest.mark.parametrize("name", HARD)
def test_the_hardest_cases_are_captured_the_asked_way(tool, name, tmp_path):
    case = _case(tool, name)
    res = tool.fly_case(case, str(tmp_path))
    assert res["complete"]
    assert res["ok"], res
    assert res["wrong_way_rows_after"] == 0
    assert res["max_abs_r_minus_R_after_m"] < 10.0          # measured 0.8-1.5 m
    assert res["reached_at_s"] is not None and res["reached_at_s"] < case["t_cap_s"]
    assert res["max_distance_m"] < case["distance_m"] + 4.0 * 600.0
