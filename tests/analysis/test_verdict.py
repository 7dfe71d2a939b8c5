"""The flown-as-asked judge (autopilot/analysis/verdict.py) on summaries that must pass and fail.

Each criterion is fed the record that meets it and the one that misses it, at its
boundary where it has one (5 % of the steps, 6 fallbacks in a row), and the judge is
fed missing and NaN figures, which must never pass for want of evidence.
"""

import copy
import math
from pathlib import Path

import numpy as np
import pytest

from autopilot.analysis.verdict import (
    MAX_FALLBACK_RUN,
    MAX_FALLBACK_SHARE,
    NOT_FLOWN,
    judge,
    longest_run,
    mark_summary,
)
from autopilot.apps.cli import results_table
from autopilot.flight.loop import EXIT_NOT_FLOWN, FlightResult

SETTLE = {"tolerances": {"h_m": 5.0}, "for_s": 10.0}


def _legs():
    """A mission's leg records as the summary writes them, every leg flown as asked."""
    return [
        {"index": 0, "name": "climb", "ended_by": "settled", "duration_s": 95.5,
         "settled": True, "settled_at_s": 85.5, "settled_condition": SETTLE},
        {"index": 1, "name": "hold", "ended_by": "duration", "duration_s": 30.0,
         "settled": None},
        {"index": 2, "name": "out", "ended_by": "turn", "duration_s": 61.0,
         "route": {"kind": "goto"}, "reached_at_s": 61.0},
        {"index": 3, "name": "circle", "ended_by": "turns", "duration_s": 200.0,
         "route": {"kind": "loiter"}, "reached_at_s": 14.5},
    ]


def _steps(n=200, fallback_at=()):
    fb = np.zeros(n)
    fb[list(fallback_at)] = 1.0
    return {"t_s": 0.5 * np.arange(n), "leg": np.minimum(np.arange(n) // 50, 3).astype(float),
            "fallback": fb}


def _summary(legs=None, steps=None, status="complete"):
    return {"status": status, "reason": "", "legs": legs if legs is not None else _legs(),
            "fallbacks": {"total": 0}}


def test_a_mission_flown_as_asked_passes():
    v = judge(_legs(), _steps(fallback_at=(3, 40, 41, 90)))
    assert v.flown_as_asked and v.reason == "" and v.legs == {} and v.causes == []
    assert v.fallback_share == pytest.approx(4 / 200) and v.fallback_run == 2


def test_a_leg_that_ended_on_its_max_s_without_settling_fails():
    legs = _legs()
    legs[0].update(ended_by="max_s", duration_s=120.0, settled=False, settled_at_s=None)
    v = judge(legs, _steps())
    assert not v.flown_as_asked
    assert v.reason == "leg 'climb' ended on its max_s after 120.0 s without settling"
    assert v.leg_why(0) == "ended on its max_s after 120.0 s without settling"
    assert set(v.legs) == {0}


def test_a_settled_condition_on_a_fixed_length_leg_is_reported_not_judged():
    legs = _legs()   # duration_s with settled: the leg measures settling, ends on time
    legs[1].update(settled=False, settled_condition=SETTLE)
    assert judge(legs, _steps()).flown_as_asked


@pytest.mark.parametrize("ended_by", ["max_s", "duration"])
def test_a_goto_that_never_reached_its_point_fails(ended_by):
    legs = _legs()
    legs[2].update(ended_by=ended_by, reached_at_s=None, duration_s=60.0)
    v = judge(legs, _steps())
    assert v.legs == {2: [f"never reached its point (ended by {ended_by} after 60.0 s)"]}
    assert v.reason.startswith("leg 'out' never reached its point")


def test_a_loiter_never_captured_fails_and_one_cut_off_before_its_turns_fails():
    legs = _legs()
    legs[3].update(ended_by="duration", reached_at_s=None)
    assert judge(legs, _steps()).legs == {
        3: ["never captured its circle (ended by duration after 200.0 s)"]}
    legs[3].update(ended_by="max_s", reached_at_s=20.0)   # on its implied time cap
    assert judge(legs, _steps()).legs == {
        3: ["ended on its time cap after 200.0 s before its turns"]}


def test_fallbacks_on_more_than_5_percent_of_the_steps_fail_at_the_boundary():
    spread = range(0, 200, 20)                      # 10 of 200 = 5 %: passes
    assert judge(_legs(), _steps(fallback_at=spread)).flown_as_asked
    v = judge(_legs(), _steps(fallback_at=[*spread, 199]))   # 11 of 200 = 5.5 %
    assert not v.flown_as_asked and MAX_FALLBACK_SHARE == 0.05
    assert v.reason == "QP fallbacks on 5.5 % of the steps (11 of 200; at most 5 %)"
    assert set(v.legs) == {0, 1, 2, 3}        # every leg the fallbacks fell on
    assert v.legs[3] == ["3 of the flight's " + v.reason]   # steps 160, 180, 199


def test_more_than_6_fallbacks_in_a_row_fail_at_the_boundary():
    assert MAX_FALLBACK_RUN == 6
    assert judge(_legs(), _steps(fallback_at=range(60, 66))).flown_as_asked
    v = judge(_legs(), _steps(fallback_at=range(60, 67)))
    assert not v.flown_as_asked and v.fallback_run == 7
    assert v.reason == "7 QP fallbacks in a row from t = 30.0 s (at most 6)"
    assert v.legs == {1: [v.reason]}


def test_a_run_across_two_legs_marks_both():
    v = judge(_legs(), _steps(fallback_at=range(47, 55)))
    assert set(v.legs) == {0, 1} and v.causes == [
        "8 QP fallbacks in a row from t = 23.5 s (at most 6)"]


def test_longest_run_finds_the_first_of_the_longest():
    assert longest_run([0, 1, 1, 0, 1, 1, 1, 0, 1, 1, 1]) == (3, 4)
    assert longest_run([]) == (0, -1) and longest_run([0, 0]) == (0, -1)


def test_nan_fallback_cells_count_as_fallbacks():
    steps = _steps()
    steps["fallback"][100:107] = np.nan
    v = judge(_legs(), steps)
    assert not v.flown_as_asked and v.fallback_run == 7


@pytest.mark.parametrize("steps", [None, {"t_s": np.zeros(3)}, _steps(n=0)])
def test_missing_step_diagnostics_fail(steps):
    v = judge(_legs(), steps)
    assert not v.flown_as_asked
    assert v.reason == "no step diagnostics (no fallback column or no steps)"


@pytest.mark.parametrize("reached", [None, math.nan, math.inf, "12"])
def test_a_missing_or_nan_reached_at_is_not_reached(reached):
    legs = _legs()
    legs[2]["reached_at_s"] = reached
    assert 2 in judge(legs, _steps()).legs


def test_missing_leg_figures_fail():
    assert judge([], _steps()).reason == "no leg records"
    assert judge(None, _steps()).reason == "no leg records"
    legs = _legs()
    del legs[1]["ended_by"]
    assert judge(legs, _steps()).legs == {1: ["no end recorded"]}
    legs = _legs()
    legs[0]["duration_s"] = math.nan    # no figure to show: still judged
    legs[0].update(ended_by="max_s", settled=False)
    assert judge(legs, _steps()).leg_why(0) == "ended on its max_s without settling"
    legs = _legs()
    legs[2]["route"] = {"kind": "spiral"}
    assert judge(legs, _steps()).legs == {2: ["route of unknown kind 'spiral'"]}


def test_a_leg_the_flight_stopped_in_is_left_to_the_status():
    legs = _legs()[:2]
    legs[1].update(ended_by="plant_health")
    s = _summary(legs, status="plant_health")
    v = mark_summary(s, _steps())
    assert v.flown_as_asked and s["status"] == "plant_health"
    assert s["legs"][1]["flown_as_asked"] is None and s["legs"][0]["flown_as_asked"] is True


def test_the_summary_is_marked_and_the_status_says_why():
    legs = _legs()
    legs[0].update(ended_by="max_s", settled=False, duration_s=120.0)
    legs[2].update(ended_by="max_s", reached_at_s=None, duration_s=60.0)
    s = _summary(legs)
    s_before = copy.deepcopy(s)
    v = mark_summary(s, _steps(fallback_at=range(100, 120)))
    assert s["status"] == NOT_FLOWN and s["reason"] == v.reason and "\n" not in v.reason
    assert s["flown_as_asked"] is False and len(s["not_flown_as_asked"]) == 4
    assert v.reason.endswith("; and 1 more")      # 3 named in the one line, then a count
    assert [leg["flown_as_asked"] for leg in s["legs"]] == [False, True, False, True]
    assert s["legs"][0]["why"] == "ended on its max_s after 120.0 s without settling"
    assert s["legs"][1]["why"] == ""
    assert s["fallbacks"]["longest_run"] == 20 and s["fallbacks"]["share"] == 0.1
    table = results_table(s)
    assert "! climb" in table and "  hold" in table and "NOT FLOWN AS ASKED" in table
    assert s_before["status"] == "complete"


def test_the_exit_code_of_a_flight_not_flown_as_asked_is_4():
    assert EXIT_NOT_FLOWN == 4
    assert FlightResult(NOT_FLOWN, "why", Path(".")).exit_code == 4
    assert FlightResult("complete", "", Path(".")).exit_code == 0
    assert FlightResult("plant_health", "", Path(".")).exit_code == 3
