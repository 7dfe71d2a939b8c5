"""The mission generator, the invariant judge and ``autopilot explore``.

The generator must write only missions the loader accepts, across the whole space it
promises; the judge must pass flights that keep the invariants and catch each broken
one: every invariant is fed a real flight that breaks it.  Flights are short, on ideal
sensors (the sensors do not change what is judged here).
"""

import csv
import dataclasses
import json
import math

import numpy as np
import pytest
import yaml
from flown import without_progress
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from autopilot.apps.cli import main
from autopilot.apps.explore.generate import (
    KINDS,
    Envelope,
    capture_bound_s,
    generate,
    loiter_radius_min_m,
)
from autopilot.apps.explore.judge import Verdict, _verdict, failures, judge_run
from autopilot.flight import fly
from autopilot.mission import parse_mission
from autopilot.model.envelope import limits_for


@pytest.fixture(scope="module")
def env():
    return Envelope.of(limits_for("c172p"))


def _mission(doc, tmp_path, name="m.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return parse_mission(doc, str(path))


# -- the generator ------------------------------------------------------------------

def test_the_same_seed_and_index_give_the_same_mission(env):
    for kind in KINDS:
        assert generate(kind, env, 7, 3) == generate(kind, env, 7, 3)
        assert generate(kind, env, 7, 3) != generate(kind, env, 7, 4)


@settings(max_examples=150, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(kind=st.sampled_from(KINDS), seed=st.integers(0, 2**31 - 1),
       index=st.integers(0, 10**6))
def test_every_generated_mission_loads(env, tmp_path, kind, seed, index):
    doc = generate(kind, env, seed, index)
    m = _mission(doc, tmp_path)
    assert m.aircraft in (None, "c172p") and len(m.legs) >= 1
    w = np.hypot(*doc["initial"]["wind_ned_mps"][:2])
    assert w <= 15.0 + 1e-9
    for leg in m.legs:
        if leg.route is not None and hasattr(leg.route, "radius_m"):
            vt = leg.setpoints["vt"]
            assert leg.route.radius_m >= loiter_radius_min_m(vt, w, 25.0) - 1.0


def test_the_generator_covers_the_space(env):
    """Loiters on, inside and outside their circle, both ways; winds to the top of the
    range; turns up to reversals; climbs, descents and relative headings."""
    dist, dirs, winds, turns, psi_rel, dh = [], set(), [], [], 0, []
    for k in range(600):
        kind = KINDS[k % 3]
        doc = generate(kind, env, 1, k)
        winds.append(np.hypot(*doc["initial"]["wind_ned_mps"][:2]))
        prev, p = None, np.zeros(2)
        course = math.radians(doc["initial"]["psi_deg"])
        h = doc["initial"]["h_m"]
        for leg in doc["legs"]:
            if "loiter" in leg:
                lo = leg["loiter"]
                c = np.array([lo["north_m"], lo["east_m"]])
                dist.append(np.hypot(*(c - p)) / lo["radius_m"])
                dirs.add(lo["direction"])
            elif "goto" in leg:
                q = np.array([leg["goto"]["north_m"], leg["goto"]["east_m"]])
                c = math.atan2(*(q - p)[::-1])
                if prev is not None:
                    turns.append(abs(math.degrees(math.remainder(c - course, 2 * math.pi))))
                prev, p, course = q, q, c
            sp = leg.get("setpoints", {})
            psi_rel += isinstance(sp.get("psi_deg"), str)
            if "h_m" in sp:
                dh.append(sp["h_m"] - h)
                h = sp["h_m"]
    dist = np.array(dist)
    assert np.any(dist < 0.01) and np.any(np.abs(dist - 1) < 0.01)       # centre, circle
    assert np.any((dist > 0.2) & (dist < 0.9)) and np.any(dist > 3.0)    # inside, far
    assert dirs == {"left", "right"}
    assert max(winds) > 13.0 and min(winds) == 0.0
    assert max(turns) > 170.0 and min(turns) < 20.0
    assert psi_rel > 20 and min(dh) < -500 and max(dh) > 500


# -- the judge, fed flights that keep and that break each invariant -------------------

def _fly(doc, tmp_path, name):
    m = _mission(doc, tmp_path, f"{name}.yaml")
    fly(m, tmp_path / name, plots=False)
    return m, tmp_path / name


def _doc(legs, **kw):
    doc = {"mission": "judged", "sensors": "ideal",
           "initial": {"h_m": 1000, "vt_mps": 45, "psi_deg": 0}, "legs": legs}
    doc.update(kw)
    return doc


@pytest.fixture(scope="module")
def straight(tmp_path_factory):
    """Two minutes due north, wings level: what a fly-away looks like."""
    tmp = tmp_path_factory.mktemp("straight")
    return _fly(_doc([{"name": "a", "setpoints": {"psi_deg": 0},
                       "end": {"duration_s": 240}}]), tmp, "straight")


@pytest.fixture(scope="module")
def circling(tmp_path_factory):
    """A right-hand loiter entered from 1200 m south of its centre, flown past its
    capture bound."""
    tmp = tmp_path_factory.mktemp("circling")
    radius = 600.0
    t_cap = capture_bound_s(1200.0, radius, 45.0)
    doc = _doc([{"name": "orbit", "loiter": {"north_m": 1200, "east_m": 0,
                                             "radius_m": radius, "direction": "right"},
                 "end": {"duration_s": round(t_cap + 60)}}])
    return _fly(doc, tmp, "circling") + (doc,)


def _names(verdicts):
    return sorted({v.invariant for v in failures(verdicts)})


def test_a_loiter_that_is_captured_keeps_every_invariant(circling):
    m, run, _ = circling
    v = judge_run(m, run)
    assert {x.invariant for x in v} >= {"fly_away", "loiter_captured", "bank", "speed",
                                       "fallbacks"}
    assert failures(v) == []
    cap = next(x for x in v if x.invariant == "loiter_captured")
    assert cap.figure < 10.0                    # ideal sensors, calm: metres off


def test_the_same_loiter_judged_the_other_way_round_is_caught(circling, tmp_path):
    _, run, doc = circling
    flipped = json.loads(json.dumps(doc))
    flipped["legs"][0]["loiter"]["direction"] = "left"
    v = judge_run(_mission(flipped, tmp_path), run)
    assert _names(v) == ["loiter_captured"]
    assert "wrong way" in next(x for x in failures(v)).detail


def test_a_loiter_never_reached_is_a_fly_away_and_not_captured(straight, tmp_path):
    _, run = straight
    doc = _doc([{"name": "a", "loiter": {"north_m": 0, "east_m": 0, "radius_m": 500,
                                         "direction": "right"},
                 "end": {"duration_s": 240}}])
    assert _names(judge_run(_mission(doc, tmp_path), run)) == ["fly_away",
                                                               "loiter_captured"]


def test_a_goto_flown_past_its_corridor_is_a_fly_away(straight, tmp_path):
    _, run = straight
    doc = _doc([{"name": "a", "goto": {"north_m": 0, "east_m": 3000},
                 "end": {"duration_s": 240}}])
    v = judge_run(_mission(doc, tmp_path), run)
    assert "fly_away" in _names(v) and "goto_reached" in _names(v)


def test_a_goto_cut_off_by_its_max_s_is_not_reached(tmp_path):
    m, run = _fly(_doc([{"name": "far", "goto": {"north_m": 20000, "east_m": 0},
                         "end": {"max_s": 60}}]), tmp_path, "far")
    v = judge_run(m, run)
    assert _names(v) == ["goto_reached"]
    assert "max_s" in failures(v)[0].detail


def test_a_bank_past_the_legs_bound_is_caught(tmp_path):
    doc = _doc([{"name": "turn", "setpoints": {"phi_deg": 30}, "end": {"duration_s": 40}}])
    m, run = _fly(doc, tmp_path, "turn")
    assert _names(judge_run(m, run)) == []
    doc["legs"][0]["setpoints"]["phi_deg"] = 10       # judged as a 10 deg turn
    assert _names(judge_run(_mission(doc, tmp_path), run)) == ["bank"]


def test_speed_below_the_stall_margin_is_caught(circling):
    m, run, _ = circling
    lim = dataclasses.replace(m.limits, vs_mps=42.0)     # as if it stalled at 42 m/s
    v = judge_run(m, run, lim=lim)
    assert _names(v) == ["speed"] and "1.1 x stall" in failures(v)[0].detail


def test_a_set_point_leg_that_does_not_get_there_is_caught(straight, tmp_path):
    _, run = straight
    doc = _doc([{"name": "a", "setpoints": {"h_m": 1300, "psi_deg": 0},
                 "end": {"duration_s": 240}}])
    v = judge_run(_mission(doc, tmp_path), run)
    assert _names(v) == ["setpoints_reached"]
    assert failures(v)[0].figure == pytest.approx(300.0 / 15.0, rel=0.01)


def test_a_fallback_storm_is_caught(tmp_path):
    doc = _doc([{"name": "hold", "setpoints": {"psi_deg": 0}, "end": {"duration_s": 30}}],
               faults=[{"at_s": 5, "kind": "solver", "for_s": 5}])
    m, run = _fly(doc, tmp_path, "storm")
    bad = [x for x in failures(judge_run(m, run)) if x.invariant == "fallbacks"]
    assert [x.figure for x in bad] == [10.0 / 60.0, 10.0]


def test_a_figure_that_is_not_finite_never_passes():
    assert not _verdict("bank", 0, math.nan, 30.0, "x").ok
    assert not _verdict("speed", None, math.inf, 30.0, "x").ok
    assert _verdict("bank", 0, 29.9, 30.0, "x").ok
    assert isinstance(_verdict("bank", 0, 1.0, 2.0, "x"), Verdict)


# -- generated missions flown and judged ----------------------------------------------

@settings(max_examples=3, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(kind=st.sampled_from(KINDS), index=st.integers(0, 10**6))
def test_generated_missions_keep_every_invariant(env, tmp_path_factory, kind, index):
    doc = generate(kind, env, 11, index, sensors=("ideal",))
    tmp = tmp_path_factory.mktemp("gen")
    m, run = _fly(doc, tmp, "gen")
    bad = failures(judge_run(m, run))
    assert bad == [], (yaml.safe_dump(doc), [b.detail for b in bad])


# -- the command ------------------------------------------------------------------

def test_explore_flies_judges_and_writes_its_table(tmp_path, capsys):
    out = tmp_path / "ex"
    rc = main(["explore", "--runs", "2", "--kind", "loiter", "--workers", "1",
               "--sensors", "ideal", "--seed", "3", "--out", str(out)])
    cap = capsys.readouterr()
    rows = list(csv.DictReader(open(out / "results.csv")))
    summary = json.loads((out / "summary.json").read_text())
    assert [r["run"] for r in rows] == ["0", "1"]
    assert summary["runs"] == 2 and rc == (0 if summary["kept_every_invariant"] == 2 else 4)
    assert "2 runs:" in cap.out and "explore: 2/2 runs" in without_progress(cap.err)


@pytest.mark.parametrize("argv, fragment", [
    (["--kind", "spiral"], "--kind 'spiral': allowed route, loiter, setpoints"),
    (["--runs", "0"], "--runs 0: allowed 1.."),
    (["--wind-max", "40"], "--wind-max 40: allowed 0..30 m/s"),
    (["--sensors", "perfect"], "--sensors 'perfect': allowed ideal, realistic"),
])
def test_explore_refuses_bad_options_in_one_line(tmp_path, capsys, argv, fragment):
    rc = main(["explore", "--out", str(tmp_path / "x"), *argv])
    err = without_progress(capsys.readouterr().err).strip().splitlines()
    assert rc == 2 and len(err) == 1 and fragment in err[0]
    assert not (tmp_path / "x").exists()
