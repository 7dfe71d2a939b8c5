"""The compiled model against the numpy/scalar model it replaced (issue 13).

tests/data/model_reference.npz holds the old model's outputs at 200 seeded states
across (and a little past) the envelope, written by tools/model_reference.py at
commit 27ad909.  The compiled physics is the same formulas in the same order, so f,
the accelerations, the propeller and the rollout agree to rounding (here they are
bit-identical to the old scalar path; the old numpy batch path differed from it by
<= 6e-16).  The old Jacobians were central differences of that numpy batch path:
its last-bit differences divided by the 2e-5 relative step give up to ~1e-10, so
they are compared at 1e-9, and the compiled Jacobians are checked exactly against
their definition (central differences of the compiled f) instead.
"""

from pathlib import Path

import numpy as np
import pytest

from autopilot.model import C172Model
from autopilot.model.engine_lag import EngineLagModel

REF = np.load(Path(__file__).parent / "data" / "model_reference.npz")
MODEL = C172Model()
LAG = EngineLagModel(MODEL, 1.3)


def _rel(a, b):
    return float(np.max(np.abs(np.asarray(a) - b) / np.maximum(1.0, np.abs(b))))


def test_derivatives_equal_the_old_model_at_200_states():
    X, U = REF["X"], REF["U"]
    assert _rel(MODEL.f(X, U), REF["F_scalar"]) <= 1e-12
    assert _rel(MODEL.f(X, U), REF["F"]) <= 1e-12
    point = np.array([MODEL.f(x, u) for x, u in zip(X, U, strict=True)])
    assert np.array_equal(point, MODEL.f(X, U))          # one physics, point or batch
    listed = np.array([MODEL.f_scalar(x.tolist(), u.tolist()) for x, u in zip(X, U,
                                                                              strict=True)])
    assert np.array_equal(listed, point)
    assert _rel(MODEL.accelerations(X, U), REF["ACC"]) <= 1e-12


def test_propeller_equals_the_old_model():
    prop = MODEL.propulsion(REF["X"], REF["U"])
    for key in ("rpm", "thrust_n", "power_w", "v_induced_mps"):
        assert _rel(prop[key], REF["prop_" + key]) <= 1e-12, key


@pytest.mark.parametrize("switch", [str(s) for s in REF["switches"]])
def test_each_option_switch_equals_the_old_model(switch):
    got = C172Model(**{switch: False}).f(REF["X"], REF["U"])
    assert _rel(got, REF["F_no_" + switch]) <= 1e-12
    assert not np.allclose(got, REF["F_scalar"])          # the switch does something


def test_engine_lag_model_and_rollout_equal_the_old_model():
    assert _rel(LAG.f(REF["X13"], REF["U"]), REF["F13"]) <= 1e-12
    x0 = np.append(REF["x_trim"], REF["u_trim"][0])
    X, F = LAG.rollout(x0, REF["plan"], 0.5, 3)
    assert _rel(X, REF["X_roll"]) <= 1e-12 and _rel(F, REF["F_roll"]) <= 1e-12


def test_jacobians_equal_the_old_model_within_the_differencing_noise():
    n = len(REF["A"])
    A, B = MODEL.jacobians(REF["X"][:n], REF["U"][:n])
    assert _rel(A, REF["A"]) <= 1e-9 and _rel(B, REF["B"]) <= 1e-9
    A13, B13 = LAG.jacobians(REF["X13"][:n], REF["U"][:n])
    assert _rel(A13, REF["A13"]) <= 1e-9 and _rel(B13, REF["B13"]) <= 1e-9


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
    """The compiled RK4 is the generic RK4 of autopilot.mpc.linearize on the model's f."""
    from autopilot.mpc.linearize import rk4_rollout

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
    from autopilot.model import C172Model

    x, u = MODEL.trim(45.0, 1000.0)
    x = np.array(x, dtype=float)
    x[7] = 0.2   # q, rad/s
    live_gyro = MODEL.f(x, u)
    live_none = C172Model(gyroscopic=False).f(x, u)
    assert abs(live_gyro[6] - live_none[6]) > 1e-4      # the running rotor couples (2.9e-4)
    dead_gyro = MODEL.with_engine(False).f(x, u)
    dead_none = C172Model(gyroscopic=False).with_engine(False).f(x, u)
    np.testing.assert_array_equal(dead_gyro, dead_none)
