"""Sensor faults on the real sensors, flown: the estimator rides through a
lost GPS, a frozen pitot and a magnetometer bias, the controller flies on, unaware.

The shipped missions ``missions/faults/{gps-lost,pitot-freeze,mag-bias}.yaml``
(realistic sensors, seed 0); floors about twice the figures measured
(docs/faults.md, "Sensor faults on real sensors"), each tighter than the floor
given there."""

from pathlib import Path

import numpy as np
import pytest

from autopilot.core.states import wrap_180
from autopilot.flight import fly
from autopilot.mission import load_mission
from autopilot.record.log import read_log

FAULTS = Path(__file__).resolve().parents[2] / "missions" / "faults"


def _fly(name, tmp_path):
    res = fly(load_mission(FAULTS / f"{name}.yaml"), tmp_path, plots=False)
    assert res.status == "complete" and res.summary["fallbacks"]["total"] == 0
    return res, read_log(tmp_path / "flight.csv")


def _flagged(data, what):
    """Times of the rows whose sensor column names ``what``."""
    return data["t_s"][[what in str(s).split(";") for s in data["sensor"]]]


def test_gps_lost_for_60_s_in_a_5_mps_wind(tmp_path):
    """Dead reckoning on the wind estimate through the turn: the position error when
    the fixes come back 6.1 m (floor 30 m); altitude and airspeed held as with
    GPS (largest |h - h_sp| 0.49 m, |vt - vt_sp| 0.11 m/s after the first 10 s)."""
    res, data = _fly("gps-lost", tmp_path)
    t = data["t_s"]
    lost = _flagged(data, "gps:lost")
    # flagged 1 s after the last fix, until the first new one has arrived (0.1 s late)
    assert lost[0] == pytest.approx(21.0) and lost[-1] == pytest.approx(80.0)
    err = np.hypot(data["est_xN_m"] - data["xN_m"], data["est_yE_m"] - data["yE_m"])
    end = np.searchsorted(t, 80.0)
    assert err[end] <= 12.0
    assert err[end] > 2.0 * err[np.searchsorted(t, 19.0)]   # it did dead-reckon
    assert err[-1] <= 3.0                                  # and took the fixes again
    late = t >= 10.0
    assert np.max(np.abs(data["h_m"] - data["h_sp_m"])[late]) <= 1.0
    assert np.max(np.abs(data["vt_mps"] - data["vt_sp_mps"])[late]) <= 0.25


def test_a_frozen_pitot_is_found_and_the_speed_change_flown_on(tmp_path):
    """Frozen at 10 s as the speed change 45 -> 52 m/s begins: flagged 0.5 s later
    (the next period: a noisy sensor repeating itself for 0.2 s; floor 5 s); the
    airspeed from the GPS and the held wind: the speed change settles, and from 40 s
    on |vt - vt_sp| stays within 0.105 m/s (floor 2 m/s); the airspeed estimate
    within 0.17 m/s of the truth from the freeze on."""
    res, data = _fly("pitot-freeze", tmp_path)
    frozen = _flagged(data, "pitot:frozen")
    assert frozen[0] - 10.0 <= 1.0
    assert np.all(np.diff(frozen) == pytest.approx(0.5))   # flagged to the end
    t = data["t_s"]
    late = t >= 40.0
    assert np.max(np.abs(data["vt_mps"] - data["vt_sp_mps"])[late]) <= 0.21
    assert np.max(np.abs(data["est_vt_mps"] - data["vt_mps"])[t >= 10.0]) <= 0.35
    events = [e["what"] for e in res.summary["events"]]
    assert any(w.startswith("pitot: frozen") for w in events)


def test_a_magnetometer_bias_is_refused_and_the_heading_kept(tmp_path):
    """10 deg off from 20 s in the heading change: inconsistent after 1.5 s, not
    fused; the heading from the gyros and the GPS track stays within 0.19 deg of the
    truth and the heading change ends within 0.28 deg of 90 (a 10 deg error if the
    magnetometer were believed)."""
    res, data = _fly("mag-bias", tmp_path)
    flagged = _flagged(data, "mag:inconsistent")
    assert 20.0 < flagged[0] <= 23.0
    err = wrap_180(data["est_psi_deg"] - data["psi_deg"])
    assert np.max(np.abs(err)) <= 0.4
    t = data["t_s"]
    assert np.max(np.abs(wrap_180(data["psi_deg"] - 90.0)[t >= 60.0])) <= 0.55
