"""A campaign run's criteria (``evaluate_run_dir``) on real runs that must fail.

One short real c172p run meets every criterion; the same mission stopped half way
(a run that did not complete) fails whatever its figures; a criterion whose figure
the run cannot give (a state no leg holds, a column the log lacks) fails as "none";
a figure that is not a number fails; and one sample of the log moved just past a
limit flips the run from passed to failed, naming the criterion.
"""

import copy
import csv
import json
import shutil

import pytest
from flown import Flown

from autopilot.apps.campaign.worker import criteria_limits, evaluate_run_dir
from autopilot.mission import parse_mission

MISSION = {"mission": "campaign-run", "initial": {"h_m": 1000, "vt_mps": 45, "psi_deg": 0},
           "legs": [{"name": "turn", "setpoints": {"vt_mps": 45, "psi_deg": 30, "h_m": 1000},
                     "end": {"settled": {"tolerances": {"psi_deg": 1.0}, "for_s": 3},
                             "max_s": 40}}]}
CRITERIA = {"settled": True, "max_abs_dev": {"h_m": 15.0}, "max_abs": {"beta_deg": 5.0},
            "fallbacks": 0}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    base = tmp_path_factory.mktemp("campaign-criteria")
    mission = parse_mission(copy.deepcopy(MISSION), "campaign-run")
    whole = Flown(mission, base / "whole", plots=False)
    cut = Flown(mission, base / "cut", plots=False, stop_after_s=10.0)
    return mission, whole, cut


def _copy(run, tmp_path):
    out = tmp_path / "run"
    shutil.copytree(run.dir, out, ignore=shutil.ignore_patterns(".jsbsim", "plots"))
    return out


def _edit_cell(run_dir, col, row, text):
    """Row ``row`` of flight.csv's column ``col`` set to ``text`` (the file rewritten)."""
    path = run_dir / "flight.csv"
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    rows[1 + row][rows[0].index(col)] = text
    with open(path, "w", newline="", encoding="utf-8") as f:
        csv.writer(f, lineterminator="\n").writerows(rows)


def test_the_real_run_meets_every_criterion(runs):
    mission, whole, _ = runs
    ev = evaluate_run_dir(whole.dir, CRITERIA, mission)
    assert ev["flight_status"] == "complete" and ev["failures"] == [], ev["failures"]
    assert set(ev["figures"]) == set(criteria_limits(CRITERIA))
    assert ev["figures"]["crit.unsettled_legs"] == 0
    assert ev["figures"]["crit.max_abs_dev.h_m"] < 5.0


def test_a_run_that_did_not_complete_fails_on_good_figures(runs):
    mission, _, cut = runs
    assert cut.summary["status"] == "interrupted"
    crit = dict(CRITERIA, settled=False)         # (its leg had not settled yet)
    ev = evaluate_run_dir(cut.dir, crit, mission)
    # every figure within its limit: only the status fails it
    limits = criteria_limits(crit)
    assert all(v is not None and v <= limits[k] for k, v in ev["figures"].items()), ev
    assert ev["flight_status"] == "interrupted"
    assert len(ev["failures"]) == 1 and ev["failures"][0].startswith("flight interrupted")


@pytest.mark.parametrize("status", ["error", "plant_health", ""])
def test_any_status_but_complete_fails(runs, tmp_path, status):
    mission, whole, _ = runs
    run = _copy(whole, tmp_path)
    summary = json.loads((run / "summary.json").read_text())
    summary["status"] = status
    (run / "summary.json").write_text(json.dumps(summary))
    ev = evaluate_run_dir(run, CRITERIA, mission)
    assert [f for f in ev["failures"] if f.startswith("flight")], ev


@pytest.mark.parametrize("criteria, column", [
    ({"max_abs_dev": {"phi_deg": 5.0}}, "crit.max_abs_dev.phi_deg"),   # no leg holds phi
    ({"max_abs": {"no_such_column": 5.0}}, "crit.max_abs.no_such_column"),
])
def test_a_criterion_with_no_figure_fails(runs, criteria, column):
    mission, whole, _ = runs
    ev = evaluate_run_dir(whole.dir, criteria, mission)
    assert ev["figures"][column] is None
    name = column[len("crit."):]
    assert ev["failures"] == [f"{name} none > 5"]


def test_a_figure_that_is_not_a_number_fails(runs, tmp_path):
    """A NaN in a judged column gives a NaN figure: not within any limit."""
    mission, whole, _ = runs
    run = _copy(whole, tmp_path)
    _edit_cell(run, "beta_deg", 8, "nan")
    _edit_cell(run, "h_m", 9, "nan")
    ev = evaluate_run_dir(run, CRITERIA, mission)
    failed = {f.split(" ")[0] for f in ev["failures"]}
    assert {"max_abs.beta_deg", "max_abs_dev.h_m"} <= failed, ev["failures"]


@pytest.mark.parametrize("delta, fails", [(15.05, True), (14.95, False)])
def test_one_altitude_sample_past_its_limit_fails_the_run(runs, tmp_path, delta, fails):
    mission, whole, _ = runs
    run = _copy(whole, tmp_path)
    _edit_cell(run, "h_m", 10, repr(1000.0 + delta))
    ev = evaluate_run_dir(run, CRITERIA, mission)
    assert ev["figures"]["crit.max_abs_dev.h_m"] == pytest.approx(delta)
    assert ev["failures"] == (["max_abs_dev.h_m 15.05 > 15"] if fails else [])


def test_each_criterion_fails_on_one_edit_past_its_limit(runs, tmp_path):
    """settled: the leg's summary says it did not settle; max_abs: one sideslip cell
    5.05 deg (limit 5); fallbacks: one step fell back (limit 0)."""
    mission, whole, _ = runs
    unsettled = _copy(whole, tmp_path / "a")
    summary = json.loads((unsettled / "summary.json").read_text())
    summary["legs"][0]["settled"] = False
    (unsettled / "summary.json").write_text(json.dumps(summary))
    slipped = _copy(whole, tmp_path / "b")
    _edit_cell(slipped, "beta_deg", 12, "-5.05")
    fell_back = _copy(whole, tmp_path / "c")
    _edit_cell(fell_back, "fallback", 12, "1")
    for run, failure in ((unsettled, "unsettled_legs 1 > 0"),
                         (slipped, "max_abs.beta_deg 5.05 > 5"),
                         (fell_back, "fallbacks 1 > 0")):
        ev = evaluate_run_dir(run, CRITERIA, mission)
        assert ev["failures"] == [failure], (failure, ev["failures"])
