"""After an engine failure the legs after it still steer: a heading leg turns, a route
leg flies to its point, each at the glide's airspeed with the altitude free."""

import json
from pathlib import Path

import numpy as np
import pytest

from autopilot.core.states import wrap_180
from autopilot.flight import fly
from autopilot.mission import load_mission
from autopilot.record.log import read_log

pytestmark = pytest.mark.slow

MISSION = Path(__file__).resolve().parents[2] / "missions" / "faults" / "engine-out-turn.yaml"


@pytest.fixture(scope="module")
def flown(tmp_path_factory):
    out = tmp_path_factory.mktemp("glide") / "run"
    mission = load_mission(MISSION)
    result = fly(mission, out, plots=False)
    return mission, result, read_log(out / "flight.csv"), json.loads(
        (out / "summary.json").read_text())


def test_the_turn_after_the_failure_is_flown(flown):
    _, result, log, summary = flown
    assert result.status == "complete"
    turn = summary["legs"][1]
    rows = (log["leg"] == 1) & (log["t_s"] >= turn["t_end_s"] - 20.0)
    psi_sp = turn["setpoints"]["psi_sp_deg"]
    assert abs(wrap_180(psi_sp - 90.0)) < 3.0              # +90 from about north
    err = np.abs(wrap_180(log["psi_deg"][rows] - psi_sp))
    assert np.max(err) <= 5.0                             # the floor: within 5 deg
    assert np.all(np.abs(log["vt_mps"][rows] - summary["glide"]["vt_mps"]) < 2.0)


def test_the_route_after_the_failure_reaches_its_point(flown):
    _, _, log, summary = flown
    leg = summary["legs"][2]
    assert leg["ended_by"] == "waypoint" and leg["reached_at_s"] is not None
    rows = log["leg"] == 2
    # gliding all the way: the altitude falls, the throttle stays shut
    assert log["h_m"][rows][-1] < log["h_m"][rows][0] - 100.0
    assert np.all(log["thtl"][rows] == 0.0)
    assert leg["cross_track"]["max_abs_m"] < 60.0          # measured 32 m


def test_the_leg_in_force_glides_on_the_heading_of_the_announcement(flown):
    _, _, log, summary = flown
    rows = (log["leg"] == 0) & (log["t_s"] >= 15.0)
    assert np.max(np.abs(wrap_180(log["psi_deg"][rows] - summary["glide"]["psi_deg"]))) < 2.0
    told = [e for e in summary["events"] if e["kind"] == "target"]
    assert told and "later legs keep their heading, bank or route" in told[0]["what"]
