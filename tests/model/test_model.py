"""Unit tests of autopilot.model (no JSBSim): paths agree, Jacobians, trim, options."""

import math

import numpy as np
import pytest
from c172p_facts import U_MAX, U_MIN

from autopilot.core.errors import AutopilotError
from autopilot.model import AircraftModel, model_for


@pytest.fixture(scope="module")
def model():
    return model_for("c172p")


def _random_points(n, seed=7):
    rng = np.random.default_rng(seed)
    d = math.radians
    X = np.zeros((n, 12))
    X[:, 0] = rng.uniform(30, 65, n)
    X[:, 1] = rng.uniform(d(-4), d(12), n)
    X[:, 2] = rng.uniform(d(-8), d(8), n)
    X[:, 3] = rng.uniform(d(-45), d(45), n)
    X[:, 4] = X[:, 1] + rng.uniform(d(-5), d(5), n)
    X[:, 5] = rng.uniform(0, 2 * math.pi, n)
    X[:, 6:9] = rng.uniform(-0.3, 0.3, (n, 3))
    X[:, 9:11] = rng.uniform(-1e4, 1e4, (n, 2))
    X[:, 11] = rng.uniform(200, 3000, n)
    return X, rng.uniform(U_MIN, U_MAX, (n, 4))


def test_scalar_and_batch_paths_agree(model):
    X, U = _random_points(300)
    Fb = model.f(X, U)
    assert Fb.shape == (300, 12)
    Fs = np.array([model.f(x, u) for x, u in zip(X, U, strict=True)])
    Fl = np.array([model.f_scalar(x.tolist(), u.tolist()) for x, u in zip(X, U, strict=True)])
    scale = np.maximum(1.0, np.abs(Fb))
    assert np.max(np.abs(Fs - Fb) / scale) < 1e-12
    assert np.array_equal(Fs, Fl)
    Ab = model.accelerations(X, U)
    As = np.array([model.accelerations(x, u) for x, u in zip(X, U, strict=True)])
    assert np.max(np.abs(As - Ab) / np.maximum(1.0, np.abs(Ab))) < 1e-12


def test_f_shapes_and_broadcast(model):
    X, U = _random_points(5)
    assert model.f(X[0], U[0]).shape == (12,)
    # one control for many states broadcasts
    np.testing.assert_array_equal(model.f(X, U[0]), model.f(X, np.tile(U[0], (5, 1))))


# Points away from every table breakpoint (CDwbh every 0.0175 rad of alpha, the rpm
# grid every 0.05 throttle / 5 m/s / 500 m) and from the |beta|, |de| kinks.
SMOOTH_POINTS = [
    ([47.3, 0.0437, 0.0523, 0.21, 0.09, 1.0, 0.05, -0.04, 0.07, 10.0, -20.0, 1234.0],
     [0.62, 2.1, -0.7, 1.3]),
    ([38.2, 0.0960, -0.0311, -0.35, 0.12, 4.0, -0.12, 0.10, -0.05, 0.0, 0.0, 2210.0],
     [0.83, -3.7, 4.2, -2.4]),
    ([57.6, 0.0090, 0.0807, 0.6, -0.02, 2.5, 0.2, 0.02, 0.11, 0.0, 0.0, 760.0],
     [0.41, 5.3, -8.1, 6.6]),
]


def _richardson_jacobian(model, x, u):
    """Reference Jacobian: Richardson-extrapolated central differences on f_scalar."""
    z = np.concatenate([x, u])

    def f(zz):
        return np.array(model.f_scalar(zz[:12].tolist(), zz[12:].tolist()))

    J = np.zeros((12, 16))
    for j in range(16):
        h = 2e-4 * max(1.0, abs(z[j]))
        e = np.zeros(16)

        def d(hh, e=e, j=j):
            e[j] = hh
            return (f(z + e) - f(z - e)) / (2 * hh)
        d1, d2, d3 = d(h), d(h / 2), d(h / 4)
        r1, r2 = (4 * d2 - d1) / 3, (4 * d3 - d2) / 3
        J[:, j] = (16 * r2 - r1) / 15
    return J[:, :12], J[:, 12:]


@pytest.mark.parametrize("x,u", SMOOTH_POINTS)
def test_jacobians_match_richardson_reference(model, x, u):
    x, u = np.array(x), np.array(u)
    A, B = model.jacobians(x, u)
    Ar, Br = _richardson_jacobian(model, x, u)
    for M, Mr in ((A, Ar), (B, Br)):
        assert np.all(np.abs(M - Mr) <= 1e-6 * np.abs(Mr) + 1e-8), np.max(np.abs(M - Mr))
    # a few known structural entries: h_dot = vt sin(theta - alpha) row, psi has no effect
    assert np.all(A[:, 5][:9] == 0.0)


def test_jacobians_batch_equals_single(model):
    X = np.array([p[0] for p in SMOOTH_POINTS])
    U = np.array([p[1] for p in SMOOTH_POINTS])
    A, B = model.jacobians(X, U)
    assert A.shape == (3, 12, 12) and B.shape == (3, 12, 4)
    for i in range(3):
        Ai, Bi = model.jacobians(X[i], U[i])
        assert np.array_equal(Ai, A[i]) and np.array_equal(Bi, B[i])
        Ai1, _ = model.jacobians(X[i:i + 1], U[i:i + 1])
        assert np.array_equal(Ai1[0], A[i])


def test_trim_straight_and_level(model):
    x, u = model.trim(vt_mps=45.0, h_m=1000.0)
    xd = model.f(x, u)
    assert x.shape == (12,) and u.shape == (4,)
    assert np.max(np.abs(xd[[0, 1, 2, 3, 4, 5, 6, 7, 8, 11]])) < 1e-8
    assert x[0] == 45.0 and x[11] == 1000.0 and x[2] == 0.0
    assert abs(x[4] - x[1]) < 1e-3 * abs(x[1]) + 1e-5      # level: theta ~ alpha
    # the propeller torque needs right-roll aileron (S-L da < 0) and a little rudder
    assert u[2] < -0.2
    assert abs(math.degrees(x[3])) < 1.0


def test_trim_turn_is_coordinated(model):
    x, u = model.trim_turn(vt_mps=45.0, h_m=1000.0, bank_deg=20.0)
    xd = model.f(x, u)
    assert abs(x[3] - math.radians(20)) < 1e-12 and x[2] == 0.0
    assert np.max(np.abs(xd[[0, 1, 2, 3, 4, 6, 7, 8, 11]])) < 1e-7
    turn_rate = model.data.g * math.tan(math.radians(20)) / 45.0
    assert xd[5] == pytest.approx(turn_rate, rel=0.01)
    x2, _ = model.trim_turn(vt_mps=45.0, h_m=1000.0, phi_rad=math.radians(20.0))
    np.testing.assert_allclose(x2, x, atol=1e-9)


def test_trim_impossible_raises(model):
    with pytest.raises(AutopilotError, match="no straight-and-level trim at vt = 15"):
        model.trim(vt_mps=15.0, h_m=1000.0)
    with pytest.raises(AutopilotError):
        model.trim_turn(45.0, 1000.0)


def test_modes_named_and_stable(model):
    x, u = model.trim(45.0, 1000.0)
    md = model.modes(x, u)
    for name in ("short_period", "phugoid", "dutch_roll", "roll", "spiral"):
        assert md[name].real < 0.0, name
    assert md["short_period"].imag > 2 * md["phugoid"].imag > 0
    assert md["roll"].real < -1.0 < md["spiral"].real


def test_options_switch_effects_off():
    x = np.array(SMOOTH_POINTS[0][0])
    u = np.array(SMOOTH_POINTS[0][1])
    full = model_for("c172p").accelerations(x, u)
    for name, k in (("alpha_dot", 4), ("propwash", 4), ("prop_torque", 3), ("gyroscopic", 5),
                    ("p_factor", 5), ("thrust_offset", 4), ("rotation_inflow", 0)):
        # (tip_mach changes nothing on the c172p: its propeller has no Mach tables)
        other = AircraftModel("c172p", **{name: False}).accelerations(x, u)
        assert abs(other[k] - full[k]) > 1e-4, name
    # no alpha_dot term: the closed form still returns alpha_dot, the lift no longer uses it
    m0 = AircraftModel("c172p", alpha_dot=False)
    assert m0.data.k_adot == 0.0


@pytest.mark.parametrize("thtl", [0.0, 1.0])
def test_throttle_jacobian_at_the_throttle_bounds_is_the_inside_slope(thtl):
    """At throttle 0 and 1 (where the MPC sits for long stretches) d f / d thtl is the
    one-sided slope from inside the range, not half of it (the rpm table's throttle
    axis extrapolates instead of clamping)."""
    m = model_for("c172p")
    x, u = m.trim(vt_mps=45.0, h_m=1200.0)
    u = u.copy()
    u[0] = thtl
    _, B = m.jacobians(x, u)
    h = 1e-4
    inside = u.copy()
    inside[0] = thtl + h if thtl == 0.0 else thtl - h
    one_sided = (m.f(x, inside) - m.f(x, u)) / (inside[0] - thtl)
    np.testing.assert_allclose(B[:, 0], one_sided, rtol=1e-2, atol=1e-6)  # halved: 50 %
    assert abs(B[0, 0]) > 0.0
