"""Missions beyond the paper's three, on JSBSim with the real INL-MPC.

- missions/tour-gusty.yaml: wind and turbulence. The controller's model knows nothing
  of either; it sees only the plant's air-relative state each step. These tests check
  that it keeps flying the tour there, and that a seeded turbulent flight is
  reproducible.
- missions/heading-bank30.yaml: a user's soft state bound (bank angle) is honoured.
"""

import json
from pathlib import Path

import numpy as np
import pytest

from autopilot.flight import fly
from autopilot.mission import load_mission
from autopilot.record.log import read_log

MISSION = Path(__file__).resolve().parents[2] / "missions" / "tour-gusty.yaml"


@pytest.fixture(scope="module")
def gusty(tmp_path_factory):
    out = tmp_path_factory.mktemp("gusty") / "run"
    mission = load_mission(MISSION)
    result = fly(mission, out, plots=False)
    return result, read_log(out / "flight.csv"), json.loads((out / "summary.json").read_text())


def test_rough_air_tour_completes_every_leg_in_order(gusty):
    result, log, summary = gusty
    assert result.status == "complete"
    assert [leg["name"] for leg in summary["legs"]] == [
        "climb", "heading-change", "coordinated-turn", "level-off"]
    assert all(leg["settled"] for leg in summary["legs"])
    assert sum(leg["fallbacks"] for leg in summary["legs"]) == 0
    assert sum(leg["bound_violations_total"] for leg in summary["legs"]) == 0


def test_rough_air_tour_holds_altitude_speed_and_sideslip(gusty):
    """Measured (seed 7, starting trimmed in the wind): |h - 1500| <= 14.7 m after the
    climb settles, |vt - 45| <= 4.9 m/s, |beta| <= 4.3 deg, turbulence sigma ~1.5 m/s."""
    _, log, summary = gusty
    t_climbed = summary["legs"][0]["t_end_s"]
    after = log["t_s"] >= t_climbed
    assert np.abs(log["h_m"][after] - 1500.0).max() < 40.0
    assert np.abs(log["vt_mps"] - 45.0).max() < 8.0
    assert np.abs(log["beta_deg"]).max() < 5.0
    assert np.all(log["mpc_iters"] <= 3)


def test_same_seed_flies_the_same_flight(tmp_path):
    """Two flights of the same seeded mission write identical states and controls."""
    mission = load_mission(MISSION)
    mission.legs = mission.legs[:1]  # the climb is enough to compare
    logs = []
    for k in range(2):
        out = tmp_path / f"run{k}"
        fly(mission, out, plots=False)
        logs.append(read_log(out / "flight.csv"))
    for col in ("h_m", "vt_mps", "beta_deg", "phi_deg", "thtl", "de_deg", "da_deg"):
        np.testing.assert_array_equal(logs[0][col], logs[1][col])


def test_a_soft_bank_bound_limits_the_heading_change(tmp_path):
    """missions/heading-bank30.yaml: the paper's heading change banks to ~45 deg; with a
    +-30 deg soft bound on phi it banks to 30.0 deg and still reaches 90 deg (measured:
    max |phi| 30.01 deg, within 1 deg of 90 from 16.5 s instead of 15.5 s)."""
    mission = load_mission(MISSION.parent / "heading-bank30.yaml")
    out = tmp_path / "run"
    result = fly(mission, out, plots=False)
    log = read_log(out / "flight.csv")
    assert result.status == "complete"
    assert np.abs(log["phi_deg"]).max() < 30.5
    late = log["t_s"] >= 30.0
    assert np.abs(log["psi_deg"][late] - 90.0).max() < 1.0
    assert np.abs(log["h_m"] - 1000.0).max() < 10.0
    assert log["fallback"].sum() == 0


WIND_START = """
mission: wind-start
sensors: ideal   # the plant's trim in a wind, not the sensors' noise
initial: {{h_m: 1200, vt_mps: 45, psi_deg: 30, wind_ned_mps: [{n}, {e}, 0]}}
legs:
  - name: hold
    setpoints: {{vt_mps: 45, beta_deg: 0, h_m: 1200}}
    q: {{vt_mps: 10, beta_deg: 1, h_m: 10}}
    end: {{duration_s: 5}}
"""


@pytest.mark.parametrize("wind", ["head", "tail", "cross"])
def test_a_wind_start_logs_the_air_relative_trim_first(tmp_path, wind):
    """The first row in a steady 8 m/s wind is the trim relative to the air
    (measured before the fix: beta -10.1 deg and vt 45.7 m/s in a crosswind, vt 37.0 /
    53.0 m/s in a head / tail wind; after it 0.000 deg and 45.000 m/s)."""
    import math

    psi = math.radians(30.0)
    toward = {"head": psi + math.pi, "tail": psi, "cross": psi + math.pi / 2}[wind]
    path = tmp_path / "wind.yaml"
    path.write_text(WIND_START.format(n=8 * math.cos(toward), e=8 * math.sin(toward)))
    fly(load_mission(path), tmp_path / "run", plots=False)
    log = read_log(tmp_path / "run" / "flight.csv")
    assert abs(log["beta_deg"][0]) <= 0.1 and abs(log["vt_mps"][0] - 45.0) <= 0.05
    # and it stays trimmed: the controller had nothing to correct
    assert np.abs(log["beta_deg"]).max() <= 0.1 and np.abs(log["vt_mps"] - 45.0).max() <= 0.05
