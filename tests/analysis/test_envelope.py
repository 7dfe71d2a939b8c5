"""Missions written with set points only fly like an autopilot, over the envelope.

Every file in missions/envelope/ (speed changes, climbs and descents, heading changes
up to 180 deg and across north, climbing turns, 20-30 deg turns, 100-3500 m,
35-60 m/s, steady winds to 10 m/s from any direction, severity-3 turbulence) gives
set points only: Q, R, typical deviations, bounds and bank limit are the
controller's defaults.  Each is flown once, on JSBSim with INL-MPC, and judged by
autopilot.analysis.criteria (the envelope floors; wider bands in turbulence).
"""

from pathlib import Path

import pytest

from autopilot.analysis.criteria import judge
from autopilot.core.yamldoc import read_yaml
from autopilot.flight import fly
from autopilot.mission import load_mission
from autopilot.record.log import read_log

pytestmark = pytest.mark.slow

MISSIONS = Path(__file__).resolve().parents[2] / "missions"
#: the envelope family, and the mission a newcomer writes (no beta_deg, every
#: leg coordinated by default; a descent that speeds up 45 -> 50 m/s)
ENVELOPE = sorted((MISSIONS / "envelope").glob("*.yaml")) + [MISSIONS / "first-mission.yaml"]


def test_the_family_covers_the_envelope():
    assert len(ENVELOPE) >= 13
    missions = [load_mission(p) for p in ENVELOPE]
    vts = [m.initial.vt_mps for m in missions] + [
        leg.setpoints["vt"] for m in missions for leg in m.legs if "vt" in leg.setpoints]
    hs = [m.initial.h_m for m in missions]
    assert min(vts) <= 38 and max(vts) >= 55 and min(hs) <= 300 and max(hs) >= 3000
    assert any(max(abs(w) for w in m.initial.wind_ned_mps) >= 7 for m in missions)
    assert any(m.initial.turbulence_severity >= 3 for m in missions)


@pytest.mark.parametrize("path", ENVELOPE, ids=[p.stem for p in ENVELOPE])
def test_set_points_only(path):
    """The files give no weights, typical deviations or bank bounds: the defaults fly."""
    for leg in read_yaml(path, str(path), "a mission YAML file")["legs"]:
        assert not {"q", "r", "typical"} & set(leg), leg["name"]
        assert "phi_deg" not in leg.get("bounds", {}).get("states", {})


@pytest.mark.parametrize("path", ENVELOPE, ids=[p.stem for p in ENVELOPE])
def test_envelope_mission_meets_every_floor(path, tmp_path):
    mission = load_mission(path)
    result = fly(mission, tmp_path / "run", plots=False)
    assert result.status == "complete", result.reason
    verdict = judge(mission, read_log(tmp_path / "run" / "flight.csv"))
    assert verdict.checks
    assert verdict.ok, "\n".join(str(c) for c in verdict.failures())


def test_the_first_mission_writes_no_sideslip_and_flies_coordinated():
    doc = read_yaml(MISSIONS / "first-mission.yaml", "first-mission.yaml", "a mission")
    assert all("beta_deg" not in leg["setpoints"] for leg in doc["legs"])
    assert all(leg.implied == ("beta",) for leg in load_mission(
        MISSIONS / "first-mission.yaml").legs)
