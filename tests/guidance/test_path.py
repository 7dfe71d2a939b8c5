"""Path geometry and the path errors' linearization, without flying.

The cross-track and course errors of ``autopilot.control.mpc.pathcost`` (compiled) against
their definition (``autopilot.guidance.path``, numpy) and their Jacobian against finite
differences; the ground velocity against the model's own position rates; the fly-by,
the turn onto a track and the loiter entry geometry; the QP's output cost giving one
plan in both QP forms."""

import math

import numpy as np
import pytest

from autopilot.control.mpc.pathcost import RouteCost
from autopilot.core.states import NX, PSI, XN, YE
from autopilot.estimation.wind import air_velocity_jacobian, air_velocity_ne
from autopilot.guidance.path import Path
from autopilot.guidance.primitives import Arc, Line
from autopilot.guidance.turns import fly_by, ground_speed_mps, turn_onto
from autopilot.model import model_for

WIND = np.array([3.0, -6.0])


def _states(rng, k, north=(3000.0, 4500.0), east=(-300.0, 600.0), n=13):
    X = np.zeros((k, n))
    X[:, 0] = 45.0 + rng.normal(0.0, 3.0, k)
    X[:, 1:5] = rng.normal(0.0, 0.15, (k, 4))
    X[:, PSI] = rng.uniform(-3.0, 3.0, k)
    X[:, XN] = np.sort(rng.uniform(*north, k))
    X[:, YE] = rng.uniform(*east, k)
    X[:, 11] = 1000.0
    return X


def _paths():
    a, b = Line([0.0, 0.0], [4000.0, 0.0]), Line([4000.0, 0.0], [4000.0, 4000.0])
    corner = fly_by(a, b, 443.0, math.radians(120.0))
    return {"fly-by": Path((a, corner.arc, b), a),
            "circle": Path((Arc([3800.0, 100.0], 600.0, -1),), None)}


def test_signs_of_the_errors():
    north = Line([0.0, 0.0], [1000.0, 0.0])
    assert north.xtrack([[500.0, 20.0]])[0] == pytest.approx(20.0)      # east: right
    right = Arc([0.0, 0.0], 500.0, 1)                                    # clockwise
    assert right.xtrack([[0.0, 520.0]])[0] == pytest.approx(-20.0)     # outside: left
    left = Arc([0.0, 0.0], 500.0, -1)
    assert left.xtrack([[0.0, 520.0]])[0] == pytest.approx(20.0)       # outside: right
    path = Path((north,), north)
    E, *_ = path.errors([[500.0, 0.0]], [[45.0 * math.cos(0.1), 45.0 * math.sin(0.1)]])
    assert E[0, 1] == pytest.approx(0.1)                                 # right of track


@pytest.mark.parametrize("name", ["fly-by", "circle"])
def test_the_compiled_errors_are_the_paths_and_their_jacobian_is_finite_differences(name):
    path = _paths()[name]
    rng = np.random.default_rng(3)
    X = _states(rng, 30)
    if name == "fly-by":      # along the track, round the turn and along the next track
        ang = np.radians(np.linspace(275.0, 355.0, 10))   # bearings from its centre
        P = np.vstack([np.column_stack([np.linspace(3000, 3500, 10), np.zeros(10)]),
                       np.column_stack([3557 + 443 * np.cos(ang), 443 + 443 * np.sin(ang)]),
                       np.column_stack([np.full(10, 4000.0), np.linspace(500, 1500, 10)])])
        X[:, [XN, YE]] = P + rng.normal(0.0, 20.0, P.shape)
    rc = RouteCost(path, WIND, X[0], [1.0, 2.0], [10.0, 0.087], 0.5)
    E, C, fade, idx = rc.errors(X)
    E_np, _, _, _ = path.errors(X[:, [XN, YE]], air_velocity_ne(X) + WIND)
    assert np.max(np.abs(E - E_np)) < 1e-9
    if name == "fly-by":
        assert set(idx.tolist()) == {0, 1, 2}   # the line, the turn and the next line
    h, worst = 1e-6, 0.0
    for i in (0, 1, 2, 3, 4, 5, XN, YE):
        Xp, Xm = X.copy(), X.copy()
        Xp[:, i] += h
        Xm[:, i] -= h
        Ep, _, _, ip = rc.errors(Xp, jac=False)
        Em, _, _, im = rc.errors(Xm, jac=False)
        same = ip == im                           # not across a primitive's gate
        worst = max(worst, float(np.max(np.abs((Ep - Em) / (2 * h) - C[:, :, i])[same])))
    assert worst < 1e-5
    # and a wrong Jacobian would be seen: the course row has a psi column of ~1 (the
    # air's share of the ground velocity, Va / Vg in a 6.7 m/s wind)
    assert np.all(np.abs(C[:, 1, PSI] - 1.0) < 0.35)


def test_the_ground_velocity_is_the_models_position_rates():
    model = model_for("c172p")
    rng = np.random.default_rng(1)
    X = _states(rng, 6, n=NX)
    F = np.array([model.f(x, np.array([0.5, 0.0, 0.0, 0.0])) for x in X])
    assert np.max(np.abs(F[:, [XN, YE]] - air_velocity_ne(X))) < 1e-10
    V, J = air_velocity_jacobian(X)
    h = 1e-6
    for i in range(6):
        Xp, Xm = X.copy(), X.copy()
        Xp[:, i] += h
        Xm[:, i] -= h
        assert np.max(np.abs((air_velocity_ne(Xp) - air_velocity_ne(Xm)) / (2 * h)
                             - J[:, :, i])) < 1e-6


def test_a_fly_by_turn_is_tangent_to_both_tracks():
    a, b = Line([0.0, 0.0], [4000.0, 0.0]), Line([4000.0, 0.0], [4000.0, -3000.0])
    c = fly_by(a, b, 500.0, math.radians(120.0))
    assert c.turn_rad == pytest.approx(-math.pi / 2) and c.anticipation_m == pytest.approx(500.0)
    arc = c.arc
    assert arc.turn == -1 and arc.radius == pytest.approx(500.0)
    for p, line in ((arc.start, a), (arc.end, b)):
        assert abs(line.xtrack(p[None])[0]) < 1e-9                   # on the track
        t_arc = arc.tangent(p[None])[0]
        assert float(t_arc @ line.t) == pytest.approx(1.0)            # along it
    # a reversal is no fly-by: it is flown over, then turned past and intercepted
    back = Line([4000.0, 0.0], [0.0, 0.0])
    over = fly_by(a, back, 500.0, math.radians(120.0))
    assert over.arc is None and over.anticipation_m == 0.0 and len(over.turnaround) == 4


def test_the_turn_onto_a_track_behind_ends_on_it_in_its_direction():
    track = Line([0.0, 0.0], [0.0, 5000.0])                 # east, from the aircraft
    prims = turn_onto([0.0, 0.0], 0.0, track, 450.0)       # heading north
    assert [type(p).__name__ for p in prims] == ["Arc", "Line", "Arc"]
    end = prims[-1].end
    assert abs(track.xtrack(end[None])[0]) < 1e-6
    assert float(prims[-1].tangent(end[None])[0] @ track.t) == pytest.approx(1.0)
    assert prims[0].turn == 1                               # the short way: right


def test_ground_speed_in_a_crosswind():
    assert ground_speed_mps(45.0, [0.0, -10.0], 0.0) == pytest.approx(math.sqrt(45**2 - 100))
    assert ground_speed_mps(45.0, [0.0, -10.0], -math.pi / 2) == pytest.approx(55.0)


def test_both_qp_forms_plan_the_same_with_a_path():
    """The output cost enters the condensed (Gy' W Gy) and the sparse form (the state
    blocks) as the same QP: one step from the same state gives the same plan."""
    from autopilot.control.mpc import INLMPC, MPCSettings, Target

    model = model_for("c172p")
    x0, u0 = model.trim(vt_mps=45.0, h_m=1000.0, psi_rad=0.0)
    x0 = np.array(x0, dtype=float)
    x0[YE] = 30.0                                            # 30 m right of the track
    q = np.zeros(NX)
    q[[0, 2, 11]] = [10.0, 30.0, 10.0]
    x_sp = np.zeros(NX)
    x_sp[0], x_sp[11] = 45.0, 1000.0
    line = Line([0.0, 0.0], [5000.0, 0.0])
    target = Target(x_sp=x_sp, q=q, path=Path((line,), line))
    plans = {}
    for form in ("condensed", "sparse"):
        ctl = INLMPC(model, MPCSettings(qp_form=form, max_iter=1, line_search=False))
        _, diag = ctl.step(x0, u0, target)
        assert not diag.fallback
        plans[form] = diag.u_plan
    scale = np.array([1.0, 40.0, 35.0, 30.0])
    assert np.max(np.abs(plans["condensed"] - plans["sparse"]) / scale) < 2e-3
    # the plan turns left, back to the track (aileron: + rolls left)
    assert plans["condensed"][:6, 2].max() > 0.2


def test_the_wind_estimator_from_position_change_against_air_data():
    from autopilot.estimation.wind import WindEstimator

    dt, wind = 0.5, np.array([2.0, -7.0])
    est = WindEstimator(dt, filter_s=10.0)
    rng = np.random.default_rng(5)
    x = _states(rng, 1, n=NX)[0]
    assert np.all(est.update(x) == 0.0)                  # one sample: no change to see
    for _ in range(25):    # the air velocity held, the position moving with it and the wind
        x = x.copy()
        x[[XN, YE]] += dt * (air_velocity_ne(x) + wind)
        w = est.update(x)
    assert np.max(np.abs(w - wind)) < 1e-9
    # a 6 m/s jump of the wind reaches the estimate filtered: after 25 samples (the
    # average of all of them until then, gain 1/k) the gain is dt / 10 s
    x2 = x.copy()
    x2[[XN, YE]] += dt * (air_velocity_ne(x2) + wind + [6.0, 0.0])
    assert est.update(x2)[0] == pytest.approx(wind[0] + 6.0 * dt / 10.0)
    # a period without a sample (a fallback) starts a new difference: no 1 s jump
    est.skip()
    x3 = x2.copy()
    x3[[XN, YE]] += 2 * dt * (air_velocity_ne(x3) + wind)
    assert est.update(x3)[0] == pytest.approx(wind[0] + 6.0 * dt / 10.0)
