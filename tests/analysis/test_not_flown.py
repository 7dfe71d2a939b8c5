"""Missions that cannot be flown as asked fail loudly: real flights, exit code 4.

A climb too long to settle in its max_s, a goto too far for its max_s and a storm of
solver failures each run to the end of their last leg and exit 4 with the reason in
one line on stderr; ``--exploratory`` keeps exit 0 with the same summary; a campaign
counts such a run as failed.  During the storm the safe attitude hold
(autopilot/flight/safehold.py) keeps the wings level and the aircraft flying.
"""

import json
from pathlib import Path

import numpy as np
import pytest
from flown import Flown

from autopilot.analysis.verdict import NOT_FLOWN
from autopilot.apps.campaign.report import make_row, summarize
from autopilot.apps.campaign.worker import fly_run
from autopilot.apps.cli import main
from autopilot.mission import load_mission
from autopilot.record.log import read_log

pytestmark = pytest.mark.slow

#: the c172p from 1000 m to 3500 m: about 5 m/s of climb at 45 m/s takes over 400 s
CLIMB = """
mission: climb-2500
sensors: ideal
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: climb
    setpoints: {vt_mps: 45, psi_deg: 0, h_m: 3500}
    end: {settled: {tolerances: {h_m: 5}, for_s: 10}, max_s: 120}
"""
#: 20 km at 45 m/s is 444 s of flight
GOTO = """
mission: goto-20km
sensors: ideal
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: far
    setpoints: {vt_mps: 45, h_m: 1000}
    goto: {north_m: 20000, east_m: 0}
    end: {max_s: 60}
"""
#: missions/faults/solver.yaml's fault, 20 s long, from 4 s into a 90 deg heading
#: change: the aircraft is banked 24 deg when the QPs start failing
STORM = """
mission: storm
sensors: ideal
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: heading-change
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: 90, h_m: 1000}
    end: {duration_s: 40}
faults:
  - {at_s: 4, kind: solver, for_s: 20}
"""


def _fly_cli(tmp_path, capsys, text, *extra):
    path = tmp_path / "mission.yaml"
    path.write_text(text)
    out = tmp_path / "run"
    code = main(["fly", str(path), "--no-plots", "--out", str(out), *extra])
    captured = capsys.readouterr()
    return code, captured, json.loads((out / "summary.json").read_text())


def test_a_climb_that_cannot_settle_in_its_max_s_exits_4(tmp_path, capsys):
    code, cap, s = _fly_cli(tmp_path, capsys, CLIMB)
    why = "leg 'climb' ended on its max_s after 120.0 s without settling"
    assert code == 4
    assert cap.err.strip().splitlines()[-1].startswith(f"autopilot: not flown as asked: {why};")
    assert s["status"] == NOT_FLOWN and s["reason"] == why and s["complete"] is True
    assert s["legs"][0]["flown_as_asked"] is False and s["legs"][0]["why"] == why[12:]
    assert s["legs"][0]["states"]["h_m"]["max_abs_dev"] > 1000   # far from 3500 m
    lines = cap.out.splitlines()
    assert any(ln.startswith("! climb") for ln in lines)
    assert lines[-1].startswith(f"climb-2500: {NOT_FLOWN} ({why})")


def test_explore_exits_0_with_the_status_still_written(tmp_path, capsys):
    code, cap, s = _fly_cli(tmp_path, capsys, CLIMB, "--exploratory", "--quiet")
    assert code == 0
    assert s["status"] == NOT_FLOWN and s["legs"][0]["flown_as_asked"] is False
    assert cap.out == "" and cap.err.strip().endswith("(--exploratory: exit 0)")


def test_a_goto_too_far_for_its_max_s_exits_4(tmp_path, capsys):
    code, cap, s = _fly_cli(tmp_path, capsys, GOTO)
    assert code == 4 and s["status"] == NOT_FLOWN
    assert s["reason"] == "leg 'far' never reached its point (ended by max_s after 60.0 s)"
    assert s["legs"][0]["reached_at_s"] is None
    xn = read_log(tmp_path / "run" / "flight.csv")["xN_m"]
    assert 2500 < xn[-1] < 2800       # 60 s at 45 m/s of the 20 km
    assert len(cap.err.strip().splitlines()) == 1


@pytest.fixture(scope="module")
def storm(tmp_path_factory):
    base = tmp_path_factory.mktemp("storm")
    (base / "storm.yaml").write_text(STORM)
    return Flown(load_mission(base / "storm.yaml"), base / "run", plots=False)


def test_a_fallback_storm_exits_4(storm):
    assert storm.result.exit_code == 4 and storm.result.status == NOT_FLOWN
    assert storm.result.reason == ("QP fallbacks on 50.0 % of the steps (40 of 80; at "
                                   "most 5 %); 40 QP fallbacks in a row from t = 4.0 s "
                                   "(at most 6)")
    assert storm.summary["fallbacks"]["longest_run"] == 40


def test_the_storm_is_flown_on_the_plan_for_3_steps_then_held(storm):
    during = (storm.t >= 4.0) & (storm.t < 24.0)
    held = np.array([s.endswith("; safe attitude hold") for s in storm["qp_status"]])
    assert np.all(storm["fallback"][during] == 1) and np.all(storm["fallback"][~during] == 0)
    assert np.array_equal(storm.t[held], storm.t[during][3:])   # from the 4th failed step
    assert set(storm["qp_status"][storm.t >= 24.0]) == {"solved"}  # the QP at once again


def test_the_safe_attitude_hold_levels_the_wings_and_keeps_flying(storm):
    t, phi, h, vt = storm.t, storm["phi_deg"], storm["h_m"], storm["vt_mps"]
    during = (t >= 4.0) & (t < 24.0)
    assert phi[t == 4.0][0] > 20.0          # the storm begins in the turn
    # measured: within 0.50 deg of wings level from 14 s, altitude within 4.05 m and
    # airspeed 44.7-45.2 m/s over the storm (replaying the plan: 25.4 deg of bank held
    # to the storm's end)
    assert np.max(np.abs(phi[(t >= 14.0) & (t < 24.0)])) < 1.0
    assert np.max(np.abs(phi[during])) <= 25.5
    assert np.ptp(h[during]) < 8.0 and np.max(np.abs(h[during] - 1000.0)) < 8.0
    assert np.all(np.abs(vt[during] - 45.0) < 1.0)
    assert np.max(np.abs(storm["theta_deg"][during])) < 10.0
    # back on the QP, the heading change is finished
    assert abs(storm["psi_deg"][-1] - 90.0) < 1.0


def test_a_campaign_run_not_flown_as_asked_counts_failed(tmp_path):
    from autopilot.apps.campaign.spec import load_campaign

    root = Path(__file__).resolve().parents[2]
    campaign = load_campaign(root / "campaigns" / "climb-dispersed.yaml")
    task = {"run": 0, "mission_text": CLIMB, "shown": "runs/0000/mission.yaml",
            "criteria": campaign.criteria.as_dict(), "keep": False, "plots": False}
    result = fly_run(task)
    assert result["status"] == "failed" and result["flight_status"] == NOT_FLOWN
    assert result["cause"].startswith("not flown as asked: leg 'climb' ended on its max_s "
                                      "after 120.0 s without settling")
    row = make_row(campaign, _plan(campaign), result)
    assert row["passed"] == "0" and row["status"] == "failed"
    s = summarize(campaign, [row], "complete")
    assert s["passed"] == 0 and s["failed"] == 1 and s["not_flown_as_asked"] == 1
    assert s["not_flown_runs"][0]["cause"] == row["cause"]


def _plan(campaign):
    from autopilot.apps.campaign.draws import RunPlan

    return RunPlan(run=0, values={k: None for k in campaign.dispersion_columns},
                   mission_text=CLIMB)
