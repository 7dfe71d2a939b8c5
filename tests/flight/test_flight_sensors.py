"""The flight on its sensors: the estimate in the loop against the truth,
ideal against realistic, the wind, the log's columns and the summary's figures.

Short real flights of the paper's heading change (missions/heading.yaml, its
controller) with the sensors replaced; floors about twice the figures measured with
seed 0 (docs/offset-free.md, "In the loop")."""

from pathlib import Path

import numpy as np
import pytest

from autopilot.core.states import wrap_180
from autopilot.core.yamldoc import read_yaml
from autopilot.estimation.disturbance import DISTURBANCE_COLUMNS
from autopilot.flight import fly
from autopilot.mission import parse_mission
from autopilot.record.columns import (
    EST_STATE_COLUMNS,
    ESTIMATE_COLUMNS,
    STATE_COLUMNS,
    WIND_COLUMNS,
)
from autopilot.record.log import read_log

HEADING = Path(__file__).resolve().parents[2] / "missions" / "heading.yaml"


def _heading(sensors, wind=None, offset_free=None):
    doc = read_yaml(HEADING, str(HEADING))
    doc["sensors"] = sensors
    if wind is not None:
        doc["initial"]["wind_ned_mps"] = wind
    if offset_free is not None:
        doc["controller"]["offset_free"] = offset_free
    return parse_mission(doc, str(HEADING))


@pytest.fixture(scope="module")
def flown(tmp_path_factory):
    """The heading change's first 60 s on ideal and on realistic sensors (seed 0)."""
    out = {}
    for name in ("ideal", "realistic"):
        d = tmp_path_factory.mktemp(name)
        res = fly(_heading(name), d, plots=False, stop_after_s=60.0)
        out[name] = (res, read_log(d / "flight.csv"))
    return out


def test_ideal_sensors_give_the_controller_the_truth(flown):
    res, data = flown["ideal"]
    for col in STATE_COLUMNS:
        np.testing.assert_array_equal(data[f"est_{col}"], data[col])
    assert all(v == 0.0 for v in res.summary["estimation"]["rms"].values())
    assert res.summary["sensors"]["preset"] == "ideal"
    assert np.all(np.isnan(data["dist_vt_mps2"]))   # the paper's controller: none


#: (column, measured RMS with seed 0 over the first 60 s, floor about twice that)
REALISTIC_RMS = [("vt_mps", 0.042, 0.085), ("alpha_deg", 0.105, 0.21),
                 ("beta_deg", 0.085, 0.17), ("phi_deg", 0.088, 0.18),
                 ("theta_deg", 0.121, 0.25), ("psi_deg", 0.083, 0.17), ("h_m", 0.069, 0.14)]


def test_realistic_sensors_estimate_within_the_floors(flown):
    """In the loop, calm air: each state's error RMS below its floor (the
    sensors' floors are looser: phi/theta/alpha/beta 0.3 deg, psi 1 deg, vt 0.2 m/s, h 0.5 m),
    and the errors are there (the checker is not fed the truth)."""
    res, data = flown["realistic"]
    rms = res.summary["estimation"]["rms"]
    for col, measured, floor in REALISTIC_RMS:
        assert rms[col] <= floor, (col, rms[col])
        assert rms[col] >= 0.2 * measured, (col, rms[col])   # an estimate, not the truth
        e = data[f"est_{col}"] - data[col]
        e = wrap_180(e) if col == "psi_deg" else e
        assert np.sqrt(np.mean(e ** 2)) == pytest.approx(rms[col], rel=1e-6)  # 9 digits
    assert res.summary["fallbacks"]["total"] == 0
    assert res.summary["sensors"]["preset"] == "realistic"
    assert res.summary["sensors"]["estimator"] == "model"


def test_the_log_has_the_estimate_the_winds_and_the_disturbances(flown, tmp_path):
    _, data = flown["realistic"]
    for col in ESTIMATE_COLUMNS:
        assert col in data
    assert set(EST_STATE_COLUMNS) == {f"est_{c}" for c in STATE_COLUMNS}
    assert np.all(np.isfinite(data["wind_n_mps"])) and np.all(data["wind_n_mps"] == 0.0)
    # the paper's controller plans without disturbances; the default one with them
    assert all(np.all(np.isnan(data[c])) for c in DISTURBANCE_COLUMNS)
    res = fly(_heading("realistic", offset_free=True), tmp_path, plots=False,
              stop_after_s=10.0)
    d2 = read_log(tmp_path / "flight.csv")
    assert all(np.all(np.isfinite(d2[c])) for c in DISTURBANCE_COLUMNS)
    legs = res.summary["legs"]
    assert legs[0]["states"]["h_m"]["steady_error"] is None   # not 60 s into the leg yet


def test_an_8_mps_wind_is_known_within_half_a_metre_per_second_after_60_s(tmp_path):
    """The heading change in an 8 m/s wind from 045, closed loop: the horizontal wind
    estimate's error after 60 s (measured 0.197 m/s with seed 0; floor 0.5)."""
    res = fly(_heading("realistic", wind=[-5.657, -5.657, 0.0]), tmp_path, plots=False)
    data = read_log(tmp_path / "flight.csv")
    late = data["t_s"] >= 60.0
    err = np.hypot(data["est_wind_n_mps"] - data["wind_n_mps"],
                   data["est_wind_e_mps"] - data["wind_e_mps"])
    assert np.max(err[late]) <= 0.4
    assert np.all(np.abs(data["wind_n_mps"] + 5.657) < 1e-3)   # the true one is logged
    assert res.summary["estimation"]["wind"]["max_mps"] < 2.0   # the aligned start
    # the steady error of the held outputs, from 60 s after the leg's start
    st = res.summary["legs"][0]["states"]
    assert abs(st["h_m"]["steady_error"]["max_abs"]) <= 3.0
    assert set(WIND_COLUMNS) <= set(data)
