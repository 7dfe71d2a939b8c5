"""Every shipped aircraft flies its own missions: real JSBSim, real files.

missions/aircraft/<name>/{climb,heading,turn}.yaml (set points only, at each
aircraft's cruise point) are flown headless and judged by ``autopilot.analysis.criteria``'s
floors, scaled to the aircraft where speed matters (|vt - vt_sp| <= max(2 m/s, 4 %),
the heading rate min(4 deg/s, 0.8 g tan 25 / V)), with checks of their own: a climb
ends within 2 m, a bank is held within 1.5 deg from 15 s on, the first row trimmed.
The worst measured figure of each check over the 18 flights is in docs/aircraft.md.
"""

import json
from pathlib import Path

import pytest

from autopilot.analysis.criteria import judge
from autopilot.flight import fly
from autopilot.mission import load_mission
from autopilot.record.log import read_log

ROOT = Path(__file__).resolve().parents[2] / "missions" / "aircraft"
AIRCRAFT = ("c172p", "c182", "pa28", "J3Cub", "t6texan2", "737")
MISSIONS = sorted(ROOT.glob("*/*.yaml"))


def test_every_shipped_aircraft_has_its_three_missions():
    assert sorted(p.name for p in ROOT.iterdir()) == sorted(AIRCRAFT)
    for name in AIRCRAFT:
        assert sorted(p.stem for p in (ROOT / name).glob("*.yaml")) == [
            "climb", "heading", "turn"], name


@pytest.mark.parametrize("path", MISSIONS, ids=lambda p: f"{p.parent.name}-{p.stem}")
def test_the_mission_meets_the_envelope_floors(path, tmp_path):
    mission = load_mission(path)
    assert mission.aircraft == path.parent.name
    result = fly(mission, tmp_path, plots=False, progress=None)
    assert result.status == "complete"
    verdict = judge(mission, read_log(tmp_path / "flight.csv"))
    assert verdict.ok, "; ".join(str(c) for c in verdict.failures)
    kinds = {c.what.split(" ")[0] for c in verdict.checks}
    assert {"|beta|", "fallbacks", "first"} <= kinds          # the checks ran
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["aircraft"] == path.parent.name
