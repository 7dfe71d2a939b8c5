"""The optional engine-lag state: its algebra, its observer, and what it buys in flight."""

import json
import math

import numpy as np
import pytest
from flown import without_progress

from autopilot.apps import cli
from autopilot.control.mpc import INLMPC, MPCSettings
from autopilot.core.errors import AutopilotError
from autopilot.model import model_for
from autopilot.model.drivers import THTL_EFF
from autopilot.model.engine_lag import EngineLagModel
from autopilot.record.log import read_log

BASE = model_for("c172p")
LAG = EngineLagModel(BASE, 1.3)


def _point(seed):
    rng = np.random.default_rng(seed)
    x, u = BASE.trim(vt_mps=45.0, h_m=1000.0)
    x = x + rng.normal(scale=[1, 0.02, 0.02, 0.1, 0.02, 0.1, 0.05, 0.05, 0.05, 10, 10, 20])
    return np.append(x, 0.55), u + rng.normal(scale=[0.05, 1, 1, 1])


def test_lagged_throttle_drives_the_engine_and_relaxes_to_the_command():
    x13, u = _point(1)
    f13 = LAG.f(x13, u)
    u_eff = u.copy()
    u_eff[0] = x13[THTL_EFF]
    np.testing.assert_array_equal(f13[:12], BASE.f(x13[:12], u_eff))
    assert f13[THTL_EFF] == pytest.approx((u[0] - 0.55) / 1.3)
    np.testing.assert_allclose(LAG.f_scalar(x13.tolist(), u.tolist()), f13, rtol=1e-12)
    X = np.stack([_point(s)[0] for s in range(5)])
    U = np.stack([_point(s)[1] for s in range(5)])
    np.testing.assert_allclose(LAG.f(X, U)[2], LAG.f(X[2], U[2]), rtol=1e-12, atol=1e-12)


def test_augmented_jacobians_equal_central_differences():
    x13, u = _point(2)
    A, B = LAG.jacobians(x13, u)
    for j in range(13):
        h = 1e-6 * max(1.0, abs(x13[j]))
        e = np.zeros(13)
        e[j] = h
        col = (LAG.f(x13 + e, u) - LAG.f(x13 - e, u)) / (2 * h)
        np.testing.assert_allclose(A[0, :, j], col, rtol=1e-5, atol=1e-7)
    for j in range(4):
        h = 1e-5 * max(1.0, abs(u[j]))
        e = np.zeros(4)
        e[j] = h
        col = (LAG.f(x13, u + e) - LAG.f(x13, u - e)) / (2 * h)
        np.testing.assert_allclose(B[0, :, j], col, rtol=1e-5, atol=1e-7)
    assert B[0, 12, 0] == pytest.approx(1 / 1.3) and np.all(B[0, :12, 0] == 0)


def test_observer_is_the_exact_lag_of_the_commands():
    x12 = BASE.trim()[0]
    x, mem = LAG.observe(x12, np.array([0.6, 0, 0, 0]), 0.5, None)
    assert x[THTL_EFF] == 0.6  # a settled engine at the first step
    x, mem = LAG.observe(x12, np.array([1.0, 0, 0, 0]), 0.5, mem)
    assert x[THTL_EFF] == pytest.approx(1.0 - 0.4 * math.exp(-0.5 / 1.3))


def test_controller_predicts_with_the_engine_lag_state_by_default():
    assert MPCSettings().engine_lag_s == 1.3
    assert INLMPC(BASE, MPCSettings()).nx == 13
    assert INLMPC(BASE, MPCSettings(engine_lag_s=0.0)).nx == 12  # the paper's 12 states


def test_engine_lag_on_a_model_without_an_engine_is_a_clear_error():
    class Plain:
        def f(self, x, u):
            return np.zeros_like(x)

        def jacobians(self, X, U):
            return np.zeros((len(X), 12, 12)), np.zeros((len(X), 12, 4))

    with pytest.raises(AutopilotError, match="engine_lag_s.*no throttle-driven engine"):
        INLMPC(Plain(), MPCSettings())
    assert INLMPC(Plain(), MPCSettings(engine_lag_s=0.0)).nx == 12


def _fly_heading(tmp_path, *extra):
    out = tmp_path / ("run" + "".join(extra).replace("=", "-"))
    assert cli.main(["fly", "missions/heading.yaml", "--out", str(out), "--no-plots",
                     "--quiet", *extra]) == 0
    return read_log(out / "flight.csv"), json.loads((out / "summary.json").read_text())


def test_engine_lag_removes_the_throttle_oscillation_in_flight(tmp_path, capsys):
    """The paper's heading change on JSBSim, after the turn (40..120 s).

    Measured: with the paper's 12-state model (``--set engine_lag_s=0``) throttle and
    airspeed keep oscillating (period ~5 s: throttle peak-to-peak 0.11, airspeed 0.29
    m/s) and most steps need a second Table 1 iteration (1.85 a step); with the
    default engine-lag state both are still (peak-to-peak < 0.001) at 1.15 iterations.
    """
    runs = {lag: _fly_heading(tmp_path, "--set", f"engine_lag_s={lag}") for lag in (0, 1.3)}
    assert runs[0][1]["cli"]["set"] == {"engine_lag_s": 0}
    p2p = {}
    for lag, (log, summary) in runs.items():
        after = log["t_s"] >= 40.0
        p2p[lag] = (np.ptp(log["thtl"][after]), np.ptp(log["vt_mps"][after]))
        leg = summary["legs"][0]
        assert leg["fallbacks"] == 0 and leg["bound_violations_total"] == 0
    assert p2p[0][0] > 0.05 and p2p[0][1] > 0.2     # the 12-state model oscillates
    assert p2p[1.3][0] < 0.02 and p2p[1.3][1] < 0.05  # the lag state settles
    assert runs[1.3][0]["mpc_iters"].mean() < runs[0][0]["mpc_iters"].mean()


@pytest.mark.parametrize("item, expect", [
    ("engine_lag_s", "allowed NAME=VALUE"),
    ("lag=1", "--set lag: unknown controller setting"),
    ("engine_lag_s=[1, 2]", "must be a number"),
    ("engine_lag_s=-1", "controller.engine_lag_s (--set)"),
])
def test_bad_set_overrides_are_one_line_errors(item, expect, tmp_path, capsys):
    out = tmp_path / "never"
    assert cli.main(["fly", "missions/climb.yaml", "--set", item, "--out", str(out)]) == 2
    err = without_progress(capsys.readouterr().err).strip()
    assert "\n" not in err and expect in err, err
    assert not out.exists()
