"""The route judge (``autopilot.analysis.routejudge``) on a real goto edited at its floors.

A real 3 km goto north in calm air passes the calm floors; one sample of its log moved
just past a floor (5 cm) fails that check alone, and just short of it still passes,
so a loosened floor is caught; a NaN sample fails the check it reaches; a log cut
short fails "complete".
"""

import copy
import math

import numpy as np
import pytest
from flown import Flown

from autopilot.analysis.routejudge import STRAIGHT_FROM_M, STRAIGHT_TO_END_M, judge
from autopilot.analysis.routes import leg_rows
from autopilot.mission import parse_mission

GOTO = {"mission": "goto-north", "sensors": "ideal",
        "initial": {"h_m": 1000, "vt_mps": 45, "psi_deg": 0},
        "legs": [{"name": "north", "goto": {"north_m": 3000, "east_m": 0},
                  "setpoints": {"vt_mps": 45, "h_m": 1000}}]}
STRAIGHT_MAX = "straight |xtrack| max (1000 m to 300 m before)"


@pytest.fixture(scope="module")
def flown(tmp_path_factory):
    base = tmp_path_factory.mktemp("routejudge")
    return Flown(parse_mission(copy.deepcopy(GOTO), "goto-north"), base / "run", plots=False)


def _failing(flown, log, complete=True):
    return sorted(c.what for c in judge(flown.mission, log, complete).failures())


def _straight_row(flown, north_m=2000.0):
    """A row of the straight part (1000 m on to 300 m before the point), near ``north_m``."""
    rows = leg_rows(flown.log, 0)
    xn = flown.log["xN_m"][rows]
    assert STRAIGHT_FROM_M < north_m < 3000.0 - STRAIGHT_TO_END_M
    return int(rows[np.argmin(np.abs(xn - north_m))])


def _edited(flown, col, row, value):
    log = copy.deepcopy(flown.log)
    log[col][row] = value
    return log


def test_the_real_goto_passes_with_margin(flown):
    v = judge(flown.mission, flown.log, flown.summary["complete"])
    assert v.ok, [str(c) for c in v.failures()]
    by = {c.what: c.measured for c in v.checks}
    assert by[STRAIGHT_MAX] < 1.0 and by["straight xtrack RMS"] < 0.5
    assert by["level |h - h_sp| max"] < 5.0


@pytest.mark.parametrize("east, fails", [(5.05, True), (-5.05, True), (4.95, False)])
def test_one_sample_past_the_straight_floor_fails(flown, east, fails):
    """The calm floor: |cross-track| <= 5 m on the straight part."""
    log = _edited(flown, "yE_m", _straight_row(flown), east)
    assert _failing(flown, log) == ([STRAIGHT_MAX] if fails else [])


@pytest.mark.parametrize("up, fails", [(10.05, True), (9.95, False)])
def test_one_altitude_sample_past_the_level_floor_fails(flown, up, fails):
    log = _edited(flown, "h_m", _straight_row(flown, 1500.0), 1000.0 + up)
    assert _failing(flown, log) == (["level |h - h_sp| max"] if fails else [])


def test_a_nan_sample_fails_the_checks_it_reaches(flown):
    log = _edited(flown, "yE_m", _straight_row(flown), math.nan)
    assert _failing(flown, log) == sorted([STRAIGHT_MAX, "straight xtrack RMS"])
    log = _edited(flown, "h_m", _straight_row(flown, 1500.0), math.nan)
    assert _failing(flown, log) == ["level |h - h_sp| max"]
    log = _edited(flown, "phi_deg", _straight_row(flown, 1500.0), math.nan)
    assert _failing(flown, log) == ["|phi| max"]


def test_a_log_cut_short_is_not_complete(flown):
    rows = leg_rows(flown.log, 0)
    cut = {k: v[: rows[len(rows) // 2]] for k, v in flown.log.items()}
    assert _failing(flown, cut, complete=False) == ["complete (0 = yes)"]
