"""A first goto leg plans the turns onto its track (``RouteLeg``, no flight).

A goto leg whose track starts where the aircraft is but points off its ground track
begins with the turns onto it: the S-turn within 90 deg, direct to the point farther
round; within 10 deg, none.  The entry starts at the aircraft in its direction and
ends on the track in the track's direction, and the path the controller is given
begins with it.
"""

import math

import numpy as np
import pytest

from autopilot.core.states import PSI, VT, XN, YE
from autopilot.guidance.primitives import Arc, Line, direction
from autopilot.mission import parse_mission
from autopilot.mission.routing import START_TURN_DEG, RouteLeg


def _mission(north, east):
    doc = {"mission": "first-goto", "sensors": "ideal",
           "initial": {"h_m": 1000, "vt_mps": 45, "psi_deg": 0},
           "legs": [{"name": "out", "goto": {"north_m": north, "east_m": east},
                     "setpoints": {"vt_mps": 45, "h_m": 1000}}]}
    return parse_mission(doc, "first-goto")


def _x(psi_deg):
    x = np.zeros(12)
    x[VT], x[PSI], x[XN], x[YE] = 45.0, math.radians(psi_deg), 0.0, 0.0
    return x


def _end(prim):
    if isinstance(prim, Line):
        return prim.b, prim.t
    return prim.end, prim.tangent(prim.end[None, :])[0]


@pytest.mark.parametrize("bearing_deg", (40.0, -60.0, 85.0))
def test_a_first_track_off_the_ground_track_begins_with_the_s_turn_onto_it(bearing_deg):
    b = 4000.0 * direction(math.radians(bearing_deg))
    leg = RouteLeg(_mission(*b), 0, 0.0, _x(0.0), None, np.zeros(2))
    assert len(leg.entry) == 2 and all(isinstance(e, Arc) for e in leg.entry)
    assert leg.entry[0].turn == int(math.copysign(1, bearing_deg))   # toward the point
    assert leg.path.primitives[:2] == leg.entry
    # from the aircraft on its course, onto the track in the track's direction
    track = leg.track
    assert np.allclose(track.a, [0.0, 0.0]) and np.allclose(track.b, b)
    end, t_end = _end(leg.entry[-1])
    assert abs(track.xtrack(end[None])[0]) < 0.5
    assert math.degrees(abs(math.remainder(math.atan2(t_end[1], t_end[0]) - track.course,
                                           2 * math.pi))) < 0.5
    start_t = leg.entry[0].tangent(np.zeros((1, 2)))[0]
    assert np.allclose(start_t, [1.0, 0.0], atol=1e-9)                  # north: psi 0


def test_a_first_point_behind_is_flown_direct_from_the_turn_toward_it():
    """The point 150 deg to the right: the turn right toward it (after the roll-in's
    straight), then the track from where the turn ends straight to the point."""
    b = 4000.0 * direction(math.radians(150.0))
    leg = RouteLeg(_mission(*b), 0, 0.0, _x(0.0), None, np.zeros(2))
    arcs = [e for e in leg.entry if isinstance(e, Arc)]
    assert arcs and all(a.turn == 1 for a in arcs)
    end, t_end = _end(leg.entry[-1])
    assert np.allclose(leg.track.a, end, atol=1e-6) and np.allclose(leg.track.b, b)
    to_b = (b - end) / np.hypot(*(b - end))
    assert float(t_end @ to_b) > math.cos(math.radians(0.5))
    assert leg.path.primitives[:len(leg.entry)] == leg.entry


def test_a_first_track_along_the_ground_track_needs_no_turn():
    b = 4000.0 * direction(math.radians(START_TURN_DEG - 4.0))
    leg = RouteLeg(_mission(*b), 0, 0.0, _x(0.0), None, np.zeros(2))
    assert leg.entry == ()
    first = leg.path.primitives[0]
    assert isinstance(first, Line)
    assert np.array_equal(first.a, leg.track.a) and np.array_equal(first.b, leg.track.b)
