"""An entry the aircraft has left is planned again from where it is (``RouteLeg``,
no flight).

A goto leg's entry (here the S-turn onto a first track 60 deg to the right) left by
more than ``LOST_ENTRY_RADII`` turn radii is replaced by the turn direct to the point
from the aircraft's position and course, its bank bound never lowered (the turn
flown so far was allowed it); within that, the plan stands.  A loiter
flown along its circle too far outside it (where its errors along the circle leave
the controller nothing to turn by: a pa28 circled 3 km out) gets an entry from there;
near the circle it keeps none.
"""

import math

import numpy as np

from autopilot.core.states import PSI, VT, XN, YE
from autopilot.guidance.primitives import Arc, direction
from autopilot.mission import parse_mission
from autopilot.mission.routing import LOST_ENTRY_RADII, RouteLeg


def _mission(leg):
    doc = {"mission": "lost", "sensors": "ideal",
           "initial": {"h_m": 1000, "vt_mps": 45, "psi_deg": 0},
           "legs": [{"name": "one", **leg, "setpoints": {"vt_mps": 45, "h_m": 1000}}]}
    return parse_mission(doc, "lost")


def _x(north, east, psi_deg):
    x = np.zeros(12)
    x[VT], x[PSI], x[XN], x[YE] = 45.0, math.radians(psi_deg), north, east
    return x


def _radius(leg):
    return leg._turn_radius(_x(0, 0, 0), np.zeros(2), 0.0)


def test_a_goto_entry_left_is_planned_again_direct_to_the_point():
    b = 5000.0 * direction(math.radians(60.0))
    leg = RouteLeg(_mission({"goto": {"north_m": b[0], "east_m": b[1]}}), 0, 0.0,
                   _x(0, 0, 0), None, np.zeros(2))
    first = leg.entry
    assert len(first) == 2 and all(isinstance(e, Arc) for e in first)
    r = _radius(leg)
    # still on its first arc, a little off it: the plan stands
    near = first[0].center + (first[0].radius + 0.3 * LOST_ENTRY_RADII * r) * direction(
        math.atan2(*(np.zeros(2) - first[0].center)[::-1]))
    assert leg.update(_x(*near, 0), np.zeros(2)) is False and leg.entry == first
    # 1.5 turn radii west of where it started, heading south: lost, direct to the point
    leg.bank_bound_rad = bound = math.radians(40.0)    # as a tight first turn had it
    assert leg.update(_x(0.0, -1.5 * r, 180.0), np.zeros(2)) is True
    assert leg.bank_bound_rad == bound                  # never lowered mid-leg
    assert leg.entry != first and leg.entry
    start = leg.path.primitives[0]
    assert float(start.gap(np.array([[0.0, -1.5 * r]]))[0]) < 1.0      # from here
    assert np.allclose(leg.track.b, b)                                  # to the point
    assert leg.record()["entry"] == [e.describe() for e in leg.entry]


def test_a_loiter_flown_far_outside_along_its_circle_gets_an_entry():
    leg = RouteLeg(_mission({"loiter": {"north_m": 0.0, "east_m": 0.0, "radius_m": 800.0,
                                        "direction": "left"}, "end": {"duration_s": 300}}), 0, 0.0,
                   _x(850.0, 0.0, 270.0), None, np.zeros(2))
    assert leg.entry == ()                   # 50 m out, along it: its own errors do
    r = _radius(leg)
    out = 800.0 + 2.0 * r                    # far out, flying along the circle (west)
    assert leg.update(_x(out, 0.0, 270.0), np.zeros(2)) is True
    assert leg.entry and isinstance(leg.path.primitives[-1], Arc)
    assert float(leg.path.primitives[0].gap(np.array([[out, 0.0]]))[0]) < 1.0
