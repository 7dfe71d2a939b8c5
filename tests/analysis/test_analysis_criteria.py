"""The envelope judge (``autopilot.analysis.criteria``) on a real flight edited at its floors.

A real c172p flight (15 s level, then 45 to 50 m/s level) passes; the same log with
one sample moved just past a floor fails that check alone, and moved just short of
it still passes, so a judge with a loosened floor (a band twice as wide, a few
metres more) is caught, not only one that ignores a gross corruption.  A figure that
is not a number never passes.
"""

import copy
import math

import numpy as np
import pytest
from flown import Flown

from autopilot.analysis.criteria import Check, Verdict, judge
from autopilot.mission import parse_mission

MISSION = {"mission": "speed-up", "initial": {"h_m": 1000, "vt_mps": 45, "psi_deg": 0},
           "legs": [{"name": "hold", "setpoints": {"vt_mps": 45, "psi_deg": 0, "h_m": 1000},
                     "end": {"duration_s": 15}},
                    {"name": "faster", "setpoints": {"vt_mps": 50, "psi_deg": 0, "h_m": 1000},
                     "end": {"duration_s": 45}}]}
SPEED_SETTLE = "speed within 1 m/s after (s)"


@pytest.fixture(scope="module")
def flown(tmp_path_factory):
    base = tmp_path_factory.mktemp("criteria")
    return Flown(parse_mission(copy.deepcopy(MISSION), "speed-up"), base / "run", plots=False)


def _failing(mission, log):
    return sorted(c.what for c in judge(mission, log).failures())


def _row_at(log, leg, t_into_s):
    """The row of leg ``leg`` ``t_into_s`` after its start."""
    rows = np.flatnonzero(log["leg"] == leg)
    t = log["t_s"][rows] - log["t_s"][rows[0]]
    return int(rows[np.searchsorted(t, t_into_s)])


def _edited(flown, col, row, value):
    log = copy.deepcopy(flown.log)
    log[col][row] = value
    return log


def test_the_real_flight_passes_with_margin(flown):
    v = judge(flown.mission, flown.log)
    assert v.ok, [str(c) for c in v.failures()]
    by = {(c.leg, c.what): c.measured for c in v.checks}
    # far enough inside each floor that the edits below are what flips it
    assert by[("faster", SPEED_SETTLE)] < 10.0
    assert by[("faster", "speed overshoot")] < 0.4
    assert by[("hold", "level |h - h_sp| max")] < 1.0


@pytest.mark.parametrize("over, fails", [(0.05, True), (-0.05, False)])
def test_one_altitude_sample_past_the_level_floor_fails_the_leg(flown, over, fails):
    """One sample of the level leg 15 m +- 5 cm above its set point."""
    row = _row_at(flown.log, 0, 8.0)
    log = _edited(flown, "h_m", row, 1000.0 + 15.0 + over)          # the floor: 15 m
    assert _failing(flown.mission, log) == (["level |h - h_sp| max"] if fails else [])


@pytest.mark.parametrize("off, fails", [(1.2, True), (0.8, False), (1.9, True)])
def test_one_speed_sample_out_of_its_band_after_30_s_fails_the_speed_change(flown, off,
                                                                            fails):
    """35 s into the speed change, one sample 1.2 m/s (or 1.9: inside twice the band)
    slow: the speed is within 1 m/s only from 35.5 s, past the 30 s allowed; 0.8 m/s
    slow is in the band.  Slow, not fast: no overshoot is added."""
    row = _row_at(flown.log, 1, 35.0)
    log = _edited(flown, "vt_mps", row, 50.0 - off)
    assert _failing(flown.mission, log) == ([SPEED_SETTLE] if fails else [])


@pytest.mark.parametrize("over, fails", [(0.55, True), (0.45, False)])
def test_one_speed_sample_past_the_overshoot_floor_fails(flown, over, fails):
    """20 s into the speed change, settled: one sample 0.55 m/s fast is an overshoot
    past the 0.5 m/s floor (and inside the 1 m/s band)."""
    row = _row_at(flown.log, 1, 20.0)
    log = _edited(flown, "vt_mps", row, 50.0 + over)
    assert _failing(flown.mission, log) == (["speed overshoot"] if fails else [])


def test_a_nan_sample_fails_the_check_it_reaches(flown):
    log = _edited(flown, "h_m", _row_at(flown.log, 0, 8.0), math.nan)
    assert _failing(flown.mission, log) == ["level |h - h_sp| max"]
    log = _edited(flown, "beta_deg", _row_at(flown.log, 1, 30.0), math.nan)
    assert _failing(flown.mission, log) == ["|beta| max"]


def test_a_figure_that_is_not_a_number_never_passes():
    for bad in (math.nan, math.inf):
        c = Check("leg", "figure", bad, 1.0)
        assert not c.ok
        assert str(c).startswith("FAIL")
    assert Check("leg", "figure", 1.0, 1.0).ok and not Check("leg", "figure", 1.01, 1.0).ok
    v = Verdict([Check("leg", "a", 0.0, 1.0), Check("leg", "b", math.nan, 1.0)])
    assert not v.ok and [c.what for c in v.failures()] == ["b"]


def test_a_leg_the_log_never_reached_fails(flown):
    """The log cut before the speed change: the second leg has no figure to pass."""
    first = int(np.flatnonzero(flown.log["leg"] == 1)[0])
    cut = {k: v[:first] for k, v in flown.log.items()}
    assert [(c.leg, c.what) for c in judge(flown.mission, cut).failures()] == [
        ("faster", "flown (0 = yes)")]
