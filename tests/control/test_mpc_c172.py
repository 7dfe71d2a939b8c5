"""INL-MPC on the controller's own C172 model (its acceptance, no JSBSim).

Flying the model with itself as the plant separates controller faults from
model-plant mismatch. The plant here is the 12-state model, so the controller
predicts with it too (``engine_lag_s = 0``): model and plant are the same.
"""

import math

import numpy as np
import pytest

from autopilot.control.mpc import INLMPC, MPCSettings, Target
from autopilot.control.mpc.settings import paper_target
from autopilot.core.errors import AutopilotError
from autopilot.core.states import BETA, DA, DE, NX, PHI, PSI, STATE_NAMES, THTL, VT, H
from autopilot.model import model_for

MODEL = model_for("c172p")
X_TRIM, U_TRIM = MODEL.trim(vt_mps=45.0, h_m=1000.0)


def own(**kw):
    """The paper's settings for flying the 12-state model with itself (no engine lag)."""
    return MPCSettings.paper(engine_lag_s=0.0, **kw)


def fly_model(target, seconds, x0=X_TRIM, u0=U_TRIM, settings=None):
    """Closed loop with the model as the plant (RK4, 16 sub-steps per dT)."""
    ctrl = INLMPC(MODEL, settings or own())
    dt = ctrl.s.dt_s
    x, u = x0.copy(), u0.copy()
    xs, us, diags = [x], [], []
    for _ in range(int(round(seconds / dt))):
        u_new, diag = ctrl.step(x, u, target)
        x = MODEL.rollout(x, u_new[None, :], dt, 16)[0][-1]
        u = u_new
        xs.append(x)
        us.append(u)
        diags.append(diag)
    return np.array(xs), np.array(us), diags, ctrl.s


@pytest.fixture(scope="module")
def first_climb_step():
    ctrl = INLMPC(MODEL, own())
    u, diag = ctrl.step(X_TRIM, U_TRIM, paper_target("climb"))
    return ctrl, u, diag


def test_rollout_substeps_are_accurate_enough():
    """The default RK4 sub-step against a 64-sub-step reference over the 10 s horizon.

    From a rolling, pitching state under an aileron/elevator doublet plan the
    default (3 sub-steps of 1/6 s: lambda h = -0.96 for the roll mode) stays within
    0.005 m/s, 0.05 deg, 0.25 deg/s and 0.05 m of the reference (measured: 0.0019,
    0.035, 0.18, 0.017), an order of magnitude below the model-plant mismatch
    (the model against JSBSim when this was measured: p95 qdot 0.06 rad/s^2, i.e.
    ~1.7 deg/s over one dT); one sub-step
    of 0.5 s (lambda h = -2.9, past RK4's stability limit) is off by degrees.
    """
    x0 = X_TRIM.copy()
    x0[6], x0[7] = 0.3, 0.1  # p, q (rad/s)
    U = np.tile(U_TRIM, (20, 1))
    U[2:6, DA] += 8.0
    U[6:10, DA] -= 8.0
    U[4:8, DE] -= 3.0
    U[:, THTL] = 0.9
    ref = MODEL.rollout(x0, U, 0.5, 64)[0]
    got = MODEL.rollout(x0, U, 0.5, MPCSettings().substeps)[0]
    err = np.abs(got - ref)
    assert err[:, VT].max() < 0.005
    assert np.degrees(err[:, 1:6].max()) < 0.05   # angles, deg
    assert np.degrees(err[:, 6:9].max()) < 0.25   # rates, deg/s
    assert err[:, 9:].max() < 0.05
    one = MODEL.rollout(x0, U, 0.5, 1)[0]
    assert not np.all(np.isfinite(one)) or np.degrees(np.abs(one - ref)[:, 6:9].max()) > 10.0


def test_first_climb_plan_linear_prediction_matches_rollout():
    """Iterating brings the plan's linear prediction onto its nonlinear rollout.

    The first climb step from trim is the largest move of the flight.  Measured at 10
    s (the end of the horizon), |h| rollout minus prediction after 3, 4 and 5
    iterations: 4.73, 0.69, 0.16 m (vt 0.36, 0.08, 0.02 m/s); after 5 within 0.5 m
    in h and 0.1 m/s in vt, and each further iteration closer than the paper's 3.
    """
    err = {}
    for n in (3, 5):
        _, diag = INLMPC(MODEL, own(max_iter=n)).step(X_TRIM, U_TRIM, paper_target("climb"))
        X_nl = MODEL.rollout(X_TRIM, diag.u_plan, 0.5, 64)[0]
        err[n] = X_nl[-1] - diag.x_pred[-1]
    diff = err[5]
    assert abs(diff[H]) < 0.5, dict(zip(STATE_NAMES, diff, strict=True))
    assert abs(diff[VT]) < 0.1, dict(zip(STATE_NAMES, diff, strict=True))
    assert np.degrees(np.abs(diff[1:6])).max() < 0.2
    assert abs(err[5][H]) < 0.25 * abs(err[3][H])


def test_first_climb_plan_climbs_within_every_bound(first_climb_step):
    ctrl, u, diag = first_climb_step
    s = ctrl.s
    assert diag.qp_status == "solved" and not diag.fallback
    assert 1 <= diag.iterations <= s.max_iter
    h = diag.x_pred[:, H]
    assert h[-1] - h[0] > 30.0  # climbs over the horizon
    assert np.all(np.diff(h[4:]) > 0)
    assert diag.u_plan[:, THTL].max() > U_TRIM[THTL] + 0.05  # throttle rises
    assert u[THTL] > U_TRIM[THTL]
    tol = 1e-6
    U = diag.u_plan
    assert np.all(U >= s.u_min - tol) and np.all(U <= s.u_max + tol)
    rates = np.diff(np.vstack([U_TRIM, U]), axis=0) / s.dt_s
    assert np.all(rates >= s.udot_min - tol) and np.all(rates <= s.udot_max + tol)
    # Only the first hc stages are free; the rest repeat u^hc (eq. 37-40).
    np.testing.assert_array_equal(U[s.hc:], np.tile(U[s.hc - 1], (s.hp - s.hc, 1)))


def test_heading_set_point_across_north_turns_the_short_way():
    """350 -> 20 deg: the plan banks right and the heading increases through north."""
    x0 = X_TRIM.copy()
    x0[PSI] = math.radians(350.0)
    target = paper_target("heading")
    target.x_sp[PSI] = math.radians(20.0)
    _, diag = INLMPC(MODEL, own()).step(x0, U_TRIM, target)
    assert diag.x_pred[:, PHI].max() > math.radians(3.0)   # right bank
    assert diag.x_pred[-1, PSI] > x0[PSI] + math.radians(5.0)  # towards 380 deg == 20 deg


def _assert_inputs_within_bounds(us, s, u_first):
    tol = 1e-9
    assert np.all(us >= s.u_min - tol) and np.all(us <= s.u_max + tol)
    rates = np.diff(np.vstack([u_first, us]), axis=0) / s.dt_s
    assert np.all(rates >= s.udot_min - tol) and np.all(rates <= s.udot_max + tol)


def test_closed_loop_on_own_model_climb():
    xs, us, diags, s = fly_model(paper_target("climb"), 150.0)
    t = np.arange(len(xs)) * s.dt_s
    reached = np.flatnonzero(xs[:, H] >= 1500.0 - 1.0)
    assert len(reached) and t[reached[0]] < 120.0
    after = t >= t[reached[0]] + 30.0
    assert np.abs(xs[after, H] - 1500.0).max() < 3.0
    assert np.abs(xs[:, VT] - 45.0).max() < 1.5
    assert np.degrees(np.abs(xs[:, PHI])).max() < 2.0
    assert not any(d.fallback for d in diags)
    _assert_inputs_within_bounds(us, s, U_TRIM)


def test_closed_loop_on_own_model_heading_change():
    xs, us, diags, s = fly_model(paper_target("heading"), 60.0)
    t = np.arange(len(xs)) * s.dt_s
    err = np.degrees(np.abs(xs[:, PSI] - math.radians(90.0)))
    assert np.all(err[t >= 30.0] < 1.0)
    assert np.abs(xs[:, H] - 1000.0).max() < 10.0
    assert np.abs(xs[:, VT] - 45.0).max() < 1.0
    assert not any(d.fallback for d in diags)
    _assert_inputs_within_bounds(us, s, U_TRIM)


def test_closed_loop_on_own_model_coordinated_turn():
    xs, us, diags, s = fly_model(paper_target("turn"), 60.0)
    t = np.arange(len(xs)) * s.dt_s
    err = np.degrees(np.abs(xs[:, PHI] - math.radians(15.0)))
    assert np.all(err[t >= 15.0] < 1.0)
    assert np.abs(xs[:, H] - 1000.0).max() < 3.0
    assert np.abs(xs[:, VT] - 45.0).max() < 1.0
    assert np.degrees(np.abs(xs[:, BETA])).max() < 0.5
    assert not any(d.fallback for d in diags)
    _assert_inputs_within_bounds(us, s, U_TRIM)


def _surface_effort(us):
    return np.abs(np.diff(us[:, 1:], axis=0)).sum(axis=0)


def test_line_search_stops_plan_cycling_in_a_descent_at_idle():
    """1500 -> 1200 m at 55 m/s: throttle sits at idle, where the thrust map is flat.

    Table 1 without the line search cycles between two extreme plans there (throttle
    0 <-> 0.2 and the elevator alternating every step). Measured on the own model
    (the generated c172p), 90 s: surface effort (sum |du|) de/da/dr 42.6/11.4/6.5 deg
    without, 13.0/1.1/0.9 deg with; the airspeed excursion 3.38 m/s without, 1.46 m/s
    with.  (At 45 m/s, where the windmilling propeller's thrust is less flat near
    idle, it does not cycle: 10.6 deg both.)
    """
    x0, u0 = MODEL.trim(vt_mps=55.0, h_m=1500.0)
    target = paper_target("climb")
    target.x_sp[H] = 1200.0
    target.x_sp[VT] = 55.0
    runs = {}
    for ls in (False, True):
        xs, us, diags, s = fly_model(target, 90.0, x0=x0, u0=u0,
                                     settings=own(line_search=ls))
        assert not any(d.fallback for d in diags)
        _assert_inputs_within_bounds(us, s, u0)
        runs[ls] = (xs, us)
    effort_off, effort_on = _surface_effort(runs[False][1]), _surface_effort(runs[True][1])
    assert effort_on[0] < 0.5 * effort_off[0]  # elevator
    vt_dev = {ls: np.abs(runs[ls][0][:, VT] - 55.0).max() for ls in runs}
    assert vt_dev[True] < vt_dev[False]
    assert np.abs(runs[True][0][-1, H] - 1200.0) < 50.0  # still descending to 1200 m


def test_time_budget_cuts_iterations_and_keeps_a_valid_plan():
    """The first climb step needs maxIter = 3 iterations; a 1 ms budget stops after the
    first (which always runs), flags it, and still returns a plan inside every bound."""
    target = paper_target("climb")
    _, free = INLMPC(MODEL, own()).step(X_TRIM, U_TRIM, target)
    assert free.iterations == 3 and not free.budget_stop
    ctrl = INLMPC(MODEL, own(time_budget_ms=1.0))
    u, diag = ctrl.step(X_TRIM, U_TRIM, target)
    assert diag.budget_stop and diag.iterations == 1 and not diag.fallback
    s = ctrl.s
    assert np.all(u >= s.u_min) and np.all(u <= s.u_max)
    assert np.all(np.abs(u - U_TRIM) <= s.udot_max * s.dt_s + 1e-9)
    assert u[THTL] > U_TRIM[THTL]  # it still climbs


def test_step_never_raises_on_a_non_finite_state():
    """A NaN state (a plant gone wrong) that the estimator may not replace (sensor checks
    off, or the very first step) is a flagged fallback, not an exception."""
    ctrl = INLMPC(MODEL, own(sensor_checks=False))
    target = paper_target("climb")
    u1, d1 = ctrl.step(X_TRIM, U_TRIM, target)
    assert not d1.fallback
    bad = X_TRIM.copy()
    bad[VT] = np.nan
    u2, d2 = ctrl.step(bad, u1, target)
    assert d2.fallback and "non-finite" in d2.qp_status
    s = ctrl.s
    assert np.all(np.isfinite(u2))
    assert np.all(np.abs(u2 - u1) <= s.udot_max * s.dt_s + 1e-9)
    np.testing.assert_allclose(u2, np.clip(d1.u_plan[1], u1 - s.udot_max * s.dt_s,
                                           u1 + s.udot_max * s.dt_s))
    first = INLMPC(MODEL, own())             # nothing to predict from yet
    assert first.step(bad, U_TRIM, target)[1].fallback


def test_a_nan_measurement_is_flown_on_the_models_prediction():
    """With the sensor checks (default) a NaN airspeed is replaced by the model's
    prediction from the last estimate: a normal step, flagged, the same control as with
    the true airspeed to within the prediction's error."""
    target = paper_target("climb")
    ctrl, ref = INLMPC(MODEL, own()), INLMPC(MODEL, own())
    u1, _ = ctrl.step(X_TRIM, U_TRIM, target)
    ref.step(X_TRIM, U_TRIM, target)
    x_next = MODEL.rollout(X_TRIM, u1[None, :], 0.5, 3)[0][-1]
    bad = x_next.copy()
    bad[VT] = np.nan
    u2, d2 = ctrl.step(bad, u1, target)
    u_ref, _ = ref.step(x_next, u1, target)
    assert not d2.fallback and d2.sensor_flags == {"vt": "nan"}
    np.testing.assert_allclose(u2, u_ref, atol=1e-6)


def test_a_fixed_input_is_held_not_a_fallback():
    """A leg may fix an input (u_min = u_max: throttle at idle for a glide)."""
    target = paper_target("climb")
    target.x_sp[H] = 900.0
    target.u_min = np.array([0.0, -20.0, -15.0, -15.0])
    target.u_max = np.array([0.0, 20.0, 20.0, 15.0])
    ctrl = INLMPC(MODEL, own())
    x, u = X_TRIM.copy(), np.array([0.0, U_TRIM[1], U_TRIM[2], U_TRIM[3]])
    for _ in range(6):
        u_new, diag = ctrl.step(x, u, target)
        assert not diag.fallback, diag.qp_status
        assert u_new[THTL] == 0.0
        x = MODEL.rollout(x, u_new[None, :], 0.5, 8)[0][-1]
        u = u_new


def test_a_failing_first_osqp_setup_is_a_fallback_and_the_controller_recovers():
    """A state OSQP cannot even set up from (vt ~ 0: non-finite QP data) must not
    raise, nor break the controller for the steps after it."""
    ctrl = INLMPC(MODEL, own())
    target = paper_target("climb")
    crazy = X_TRIM.copy()
    crazy[VT] = 1e-3
    u, diag = ctrl.step(crazy, U_TRIM, target)
    assert diag.fallback and np.all(np.isfinite(u))
    u, diag = ctrl.step(X_TRIM, U_TRIM, target)
    assert not diag.fallback and diag.qp_status == "solved"


@pytest.mark.parametrize("field, value", [("x_sp", np.nan), ("q", -1.0), ("x_typ", 0.0)])
def test_a_target_that_would_poison_the_qp_is_refused(field, value):
    kw = {"x_sp": np.zeros(NX), "q": np.ones(NX), "x_typ": np.ones(NX)}
    kw[field] = kw[field].copy()
    kw[field][0] = value
    with pytest.raises(AutopilotError, match=f"controller target '{field}'"):
        Target(**kw)
