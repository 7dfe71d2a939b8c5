"""The explore invariants (``autopilot.apps.explore.judge``) on a real set-point run
edited at its limits.

A real c172p run (70 s level, then 70 s on a heading 30 deg right) keeps every
invariant; the same run with one cell of ``flight.csv`` moved just past a limit (5 cm
at the leg's end, 0.05 deg of bank) breaks that invariant alone, and moved just short
of it keeps it; a NaN airspeed breaks ``speed``; a run cut before its second leg
breaks that leg's ``setpoints_reached`` (never flown).
"""

import copy
import csv
import json
import math
import shutil

import numpy as np
import pytest
from flown import Flown

from autopilot.apps.explore.judge import failures, judge_run
from autopilot.mission import parse_mission

MISSION = {"mission": "explore-judged", "sensors": "ideal",
           "initial": {"h_m": 1000, "vt_mps": 45, "psi_deg": 0},
           "legs": [{"name": "level", "setpoints": {"vt_mps": 45, "psi_deg": 0, "h_m": 1000},
                     "end": {"duration_s": 70}},
                    {"name": "right", "setpoints": {"vt_mps": 45, "psi_deg": 30, "h_m": 1000},
                     "end": {"duration_s": 70}}]}


@pytest.fixture(scope="module")
def flown(tmp_path_factory):
    base = tmp_path_factory.mktemp("explore-judge")
    return Flown(parse_mission(copy.deepcopy(MISSION), "explore-judged"), base / "run",
                 plots=False)


def _copy(flown, tmp_path):
    out = tmp_path / "run"
    shutil.copytree(flown.dir, out, ignore=shutil.ignore_patterns(".jsbsim", "plots"))
    return out


def _rewrite(run_dir, edit):
    """flight.csv's rows passed through ``edit`` (header, rows) -> rows."""
    path = run_dir / "flight.csv"
    with open(path, newline="", encoding="utf-8") as f:
        header, *rows = list(csv.reader(f))
    rows = edit(header, rows)
    with open(path, "w", newline="", encoding="utf-8") as f:
        csv.writer(f, lineterminator="\n").writerows([header, *rows])


def _set(run_dir, col, row, value):
    def edit(header, rows):
        rows[row][header.index(col)] = repr(float(value))
        return rows
    _rewrite(run_dir, edit)


def _broken(flown, run_dir):
    return sorted((v.invariant, v.leg) for v in failures(judge_run(flown.mission, run_dir)))


def test_the_real_run_keeps_every_invariant(flown):
    verdicts = judge_run(flown.mission, flown.dir)
    assert failures(verdicts) == [], [v.detail for v in failures(verdicts)]
    judged = {(v.invariant, v.leg) for v in verdicts}
    assert {("setpoints_reached", 0), ("setpoints_reached", 1), ("bank", 0), ("bank", 1),
            ("speed", None), ("fallbacks", None)} <= judged


@pytest.mark.parametrize("off, broken", [(15.05, True), (14.95, False)])
def test_the_legs_end_just_past_its_altitude_tolerance_breaks_it(flown, tmp_path, off,
                                                                 broken):
    run = _copy(flown, tmp_path)
    last = int(np.flatnonzero(flown.log["leg"] == 0)[-1])
    _set(run, "h_m", last, 1000.0 + off)
    assert _broken(flown, run) == ([("setpoints_reached", 0)] if broken else [])


@pytest.mark.parametrize("over, broken", [(0.05, True), (-0.05, False)])
def test_one_bank_sample_past_the_bound_and_its_slack_breaks_bank(flown, tmp_path, over,
                                                                  broken):
    """40 s into the level leg (past the first 3 s): the bound 25 deg + 3."""
    run = _copy(flown, tmp_path)
    rows = np.flatnonzero(flown.log["leg"] == 0)
    _set(run, "phi_deg", int(rows[80]), 25.0 + 3.0 + over)
    assert _broken(flown, run) == ([("bank", 0)] if broken else [])


def test_a_nan_airspeed_breaks_speed(flown, tmp_path):
    run = _copy(flown, tmp_path)
    _set(run, "vt_mps", 100, math.nan)
    assert _broken(flown, run) == [("speed", None)] * 2      # the least and the top


def test_a_set_point_leg_never_flown_is_not_reached(flown, tmp_path):
    run = _copy(flown, tmp_path)
    first = int(np.flatnonzero(flown.log["leg"] == 1)[0])
    _rewrite(run, lambda header, rows: rows[:first])
    summary = json.loads((run / "summary.json").read_text())
    summary["legs"] = summary["legs"][:1]
    (run / "summary.json").write_text(json.dumps(summary))
    bad = failures(judge_run(flown.mission, run))
    assert [(v.invariant, v.leg, v.detail) for v in bad] == [
        ("setpoints_reached", 1, "leg never flown")]
