"""The compiled model's entry points against their definitions.

One compiled module per aircraft (``autopilot.model.generated``) serves f at a point
and in a batch, the accelerations, the RK4 rollout and the Jacobians; the tests hold
each to its definition on the generated c172p at the 200 seeded states of
tests/data/model_reference.npz (across and a little past the envelope): the same
arithmetic point or batch, Jacobians exactly the central differences they are
defined as, the rollout exactly RK4 on f, the engine-lag state assembled from the
base model.  How close the model is to JSBSim is tests/model/test_model_vs_jsbsim.py's.
"""

from pathlib import Path

import numpy as np
import pytest

from autopilot.model import AircraftModel, model_for
from autopilot.model.engine_lag import EngineLagModel

REF = np.load(Path(__file__).parent.parent / "data" / "model_reference.npz")
MODEL = model_for("c172p")
LAG = EngineLagModel(MODEL, 1.3)


def _rel(a, b):
    return float(np.max(np.abs(np.asarray(a) - b) / np.maximum(1.0, np.abs(b))))


def test_one_physics_point_batch_and_list():
    """f at a point, in a batch and on plain lists is the same compiled arithmetic."""
    X, U = REF["X"], REF["U"]
    point = np.array([MODEL.f(x, u) for x, u in zip(X, U, strict=True)])
    assert np.array_equal(point, MODEL.f(X, U))
    listed = np.array([MODEL.f_scalar(x.tolist(), u.tolist()) for x, u in zip(X, U,
                                                                              strict=True)])
    assert np.array_equal(listed, point)
    acc = np.array([MODEL.accelerations(x, u) for x, u in zip(X[:20], U[:20], strict=True)])
    assert np.array_equal(acc, MODEL.accelerations(X[:20], U[:20]))


def test_engine_lag_model_is_the_base_model_driven_by_the_lagged_throttle():
    X13, U = REF["X13"], REF["U"]
    U_eff = U.copy()
    U_eff[:, 0] = X13[:, 12]
    F13 = LAG.f(X13, U)
    assert np.array_equal(F13[:, :12], MODEL.f(X13[:, :12], U_eff))
    np.testing.assert_allclose(F13[:, 12], (U[:, 0] - X13[:, 12]) / 1.3, rtol=1e-15)


def test_lag_jacobians_are_assembled_from_the_base_model():
    """A13 = [[A, B[:, 0]], [0, -1/tau]], B13 = [[0, B[:, 1:]], [1/tau, 0]] (engine_lag)."""
    X13, U = REF["X13"][:5], REF["U"][:5]
    U_eff = U.copy()
    U_eff[:, 0] = X13[:, 12]
    A, B = MODEL.jacobians(X13[:, :12], U_eff)
    A13, B13 = LAG.jacobians(X13, U)
    np.testing.assert_array_equal(A13[:, :12, :12], A)
    np.testing.assert_array_equal(A13[:, :12, 12], B[:, :, 0])
    np.testing.assert_array_equal(A13[:, 12, 12], -1.0 / 1.3)
    np.testing.assert_array_equal(B13[:, :12, 1:], B[:, :, 1:])
    np.testing.assert_array_equal(B13[:, :12, 0], 0.0)
    np.testing.assert_array_equal(B13[:, 12, 0], 1.0 / 1.3)


def _central_differences(model, x, u):
    """The definition the compiled Jacobians follow, with numpy on the compiled f."""
    z = np.concatenate([x, u])
    nx = len(x)
    J = np.zeros((nx, nx + 4))
    for j in range(nx + 4):
        if j in (9, 10):   # xN, yE: f does not depend on them
            continue
        h = model.fd_step * max(1.0, abs(z[j]))
        zp, zm = z.copy(), z.copy()
        zp[j] += h
        zm[j] -= h
        J[:, j] = (model.f(zp[:nx], zp[nx:]) - model.f(zm[:nx], zm[nx:])) / (zp[j] - zm[j])
    return J[:, :nx], J[:, nx:]


def test_compiled_jacobians_are_their_definition():
    for x, u in zip(REF["X"][:10], REF["U"][:10], strict=True):
        A, B = MODEL.jacobians(x, u)
        Ad, Bd = _central_differences(MODEL, x, u)
        assert np.array_equal(A, Ad) and np.array_equal(B, Bd)


def test_rollout_equals_rk4_on_f():
    """The compiled RK4 is the generic RK4 of autopilot.control.mpc.linearize on the model's f."""
    from autopilot.model.rollout import rk4_rollout

    x0 = np.append(REF["x_trim"], REF["u_trim"][0])
    F = np.empty((20, 13))
    X = rk4_rollout(LAG.f, x0, REF["plan"], 0.5, 3, F)
    Xc, Fc = LAG.rollout(x0, REF["plan"], 0.5, 3)
    assert _rel(Xc, X) <= 1e-12 and _rel(Fc, F) <= 1e-12


def test_stopped_engine_has_no_thrust_torque_or_angular_momentum():
    x, u = MODEL.trim(45.0, 1000.0)
    dead = MODEL.with_engine(False)
    assert MODEL.engine_running and not dead.engine_running
    prop = dead.propulsion(x, u)
    assert prop["thrust_n"] == 0.0 and prop["power_w"] == 0.0
    assert prop["v_induced_mps"] == pytest.approx(0.0, abs=1e-12)
    # without thrust the trimmed aircraft decelerates (about T / m = 0.9 m/s^2) ...
    vt_dot_live, vt_dot_dead = MODEL.f(x, u)[0], dead.f(x, u)[0]
    thrust = MODEL.propulsion(x, u)["thrust_n"]
    assert abs(vt_dot_live) < 1e-8
    assert vt_dot_dead == pytest.approx(-thrust * np.cos(x[1]) / MODEL.data.mass, rel=0.05)
    # ... and the stopped model is a copy: the running one is unchanged
    assert MODEL.f(x, u)[0] == vt_dot_live


def test_a_stopped_engine_keeps_no_propeller_angular_momentum():
    """With a pitch rate the running propeller couples into roll and yaw (p' and r' get
    c4 q h_eng and c9 q h_eng); stopped, the rates move as without gyroscopics."""

    x, u = MODEL.trim(45.0, 1000.0)
    x = np.array(x, dtype=float)
    x[7] = 0.2   # q, rad/s
    live_gyro = MODEL.f(x, u)
    live_none = AircraftModel("c172p", gyroscopic=False).f(x, u)
    assert abs(live_gyro[6] - live_none[6]) > 1e-4      # the running rotor couples (2.9e-4)
    dead_gyro = MODEL.with_engine(False).f(x, u)
    dead_none = AircraftModel("c172p", gyroscopic=False).with_engine(False).f(x, u)
    np.testing.assert_array_equal(dead_gyro, dead_none)
