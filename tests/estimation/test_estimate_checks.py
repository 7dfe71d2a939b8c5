"""The checks on the estimate (autopilot.estimation.checks, the estimate guard's: NaN,
jumps, frozen values, the air-data blend), on the C172 model.

The "sensors" here are the model itself: a measurement is the model's own one-period
prediction, so every innovation is exactly what the test puts in.
"""

import math

import numpy as np
import pytest

from autopilot.core.states import BETA, PHI, PSI, STATE_NAMES, VT, H
from autopilot.estimation.checks import (
    CALM_GUSTS_MPS,
    GUSTY_MPS,
    JUMP_LIMIT,
    MAX_SUSPECT,
    StateEstimator,
)
from autopilot.model import model_for

MODEL = model_for("c172p")
DT = 0.5


def _turning_trim():
    """A trimmed state with a bank, so the heading moves every period."""
    x, u = MODEL.trim(vt_mps=45.0, h_m=1000.0)
    x = np.array(x, dtype=float)
    x[PHI] = math.radians(10.0)
    return x, np.array(u, dtype=float)


def _predict(x, u):
    return MODEL.rollout(x, u[None, :], DT, 3)[0][-1]


def _estimator(**kw):
    est = StateEstimator(MODEL, DT, 3, **kw)
    x, u = _turning_trim()
    assert np.array_equal(est.update(x, u), x)   # the first sample: nothing to check
    est.accept(x)
    return est, x, u


def test_a_measurement_the_model_predicts_is_used_as_it_is():
    est, x, u = _estimator()
    for _ in range(5):
        x = _predict(x, u)
        got = est.update(x, u)
        assert np.array_equal(got, x) and est.flags == {}
        est.accept(got)


@pytest.mark.parametrize("state, fault, flag", [
    (VT, math.nan, "nan"),
    (H, 50.0, "jump"),                           # 50 m in 0.5 s: more than JUMP_LIMIT
    (BETA, math.radians(12.0), "jump"),
])
def test_an_implausible_sample_is_replaced_by_the_prediction(state, fault, flag):
    est, x, u = _estimator()
    pred = _predict(x, u)
    meas = pred.copy()
    meas[state] = fault if math.isnan(fault) else pred[state] + fault
    if not math.isnan(fault):
        assert abs(fault) > JUMP_LIMIT[state]
    got = est.update(meas, u)
    assert got[state] == pytest.approx(pred[state], abs=1e-12)
    assert est.flags == {STATE_NAMES[state]: flag}


def test_a_frozen_heading_is_noticed_while_the_model_turns():
    est, x, u = _estimator()
    frozen = x[PSI]
    for k in range(3):
        pred = _predict(est._x, u)
        meas = pred.copy()
        meas[PSI] = frozen                       # the sensor repeats its last value
        got = est.update(meas, u)
        est.accept(got)
        if k == 0:   # the first sample is the start value itself: seen as a change
            continue
        assert est.flags == {"psi": "frozen"}
        assert got[PSI] == pytest.approx(pred[PSI], abs=1e-12)


def test_blind_for_at_most_max_blind_s_then_the_measurement_again():
    est, x, u = _estimator(max_blind_s=2.0)
    flagged = []
    for _ in range(8):
        pred = _predict(est._x, u)
        meas = pred.copy()
        meas[VT] = math.nan
        got = est.update(meas, u)
        flagged.append(bool(est.flags))
        est.accept(np.where(np.isfinite(got), got, pred))
    # 2 s of 0.5 s periods on the prediction, then the NaN is passed on (the
    # controller falls back) and the count starts again
    assert flagged[:4] == [True] * 4 and flagged[4] is False


def test_air_data_are_blended_with_the_prediction_in_gusts_only():
    """In calm air the measurement is used as it is (blending a state estimator's
    noise only delays the state); once the innovations move like gusts (their RMS
    change past GUSTY_MPS) the air data are blended with gain ``air_data_gain``."""
    est, x, u = _estimator(air_data_gain=0.3)
    pred = _predict(x, u)
    meas = pred.copy()
    meas[VT] += 0.01                             # calm: the model's own mismatch
    got = est.update(meas, u)
    assert got[VT] == meas[VT] and est.blend_gain()[VT] == 1.0
    for k in range(30):                          # gusts of +-1 m/s, period to period
        est.accept(got)
        pred = _predict(got, u)
        meas = pred.copy()
        meas[VT] += 1.0 if k % 2 else -1.0
        meas[H] += 0.5                           # not air data: used as measured
        got = est.update(meas, u)
    assert est.gusts[VT] > GUSTY_MPS
    assert got[VT] == pytest.approx(pred[VT] + 0.3 * (meas[VT] - pred[VT]), abs=1e-12)
    assert got[H] == meas[H] and est.flags == {}
    # between calm and gusty the gain goes from 1 to the setting
    est._innov_ms[VT] = 2.0 * (0.5 * (CALM_GUSTS_MPS + GUSTY_MPS)) ** 2
    assert est.blend_gain()[VT] == pytest.approx(0.65)
    paper, _, _ = _estimator(air_data_gain=1.0)
    paper._innov_ms[VT] = 10.0
    assert np.all(paper.blend_gain() == 1.0)     # the paper's: never blended


def test_many_suspects_at_once_mean_the_estimate_is_off_not_the_sensors():
    est, x, u = _estimator()
    pred = _predict(x, u)
    meas = pred.copy()
    for i in (H, VT, BETA)[:MAX_SUSPECT + 1]:
        meas[i] += 2.0 * JUMP_LIMIT[i]
    got = est.update(meas, u)
    assert np.array_equal(got, meas) and est.flags == {}


def test_as_many_suspects_as_allowed_are_all_flown_on_the_prediction():
    """Exactly MAX_SUSPECT (2) implausible states at once are two failed sensors, not a
    wrong estimate: both are replaced by the prediction; one more and none is."""
    assert MAX_SUSPECT == 2
    est, x, u = _estimator()
    pred = _predict(x, u)
    meas = pred.copy()
    for i in (H, VT)[:MAX_SUSPECT]:
        meas[i] += 2.0 * JUMP_LIMIT[i]
    got = est.update(meas, u)
    assert est.flags == {"h": "jump", "vt": "jump"}
    assert got[H] == pytest.approx(pred[H]) and got[VT] == pytest.approx(pred[VT])
