"""Offset-free tracking: the disturbance model's detectability at every
shipped aircraft's trim, the observer on the controller's own model, and the real
closed loop on JSBSim with a loading the model does not know (docs/offset-free.md)."""

import math

import numpy as np
import pytest

from autopilot.control.mpc.linearize import discretize
from autopilot.core.states import NX, VT, XN, YE, H, Q
from autopilot.estimation.checks import StateEstimator
from autopilot.estimation.disturbance import (
    D_MAX,
    DISTURBED,
    ND,
    DisturbanceObserver,
    detectability,
    disturbance_matrix,
    gamma_of,
    xdot_bias,
)
from autopilot.flight.loop import Flight, make_controller, make_plant
from autopilot.mission import parse_mission
from autopilot.model import model_for
from autopilot.model.engine_lag import EngineLagModel
from autopilot.model.envelope import limits_for
from autopilot.record.log import FlightLog, read_log

DT = 0.5


def _cruise_trim(aircraft):
    def make():
        model = model_for(aircraft)
        h, vt = limits_for(aircraft).cruise
        x, u = model.trim(vt_mps=vt, h_m=h)
        return model, x, u
    return make


def _lag_trim(aircraft):
    def make():
        base, x, u = _cruise_trim(aircraft)()
        return EngineLagModel(base, limits_for(aircraft).engine_tau_s), np.append(x, u[0]), u
    return make


#: every shipped aircraft's prediction model at its cruise trim, as the controller
#: builds it (name, () -> (model, x_trim, u_trim)); the engine-lag form is the default
TRIMMED_MODELS = [("c172p", _cruise_trim("c172p"))] + [
    (f"{a}+engine-lag", _lag_trim(a)) for a in ("c172p", "c182", "pa28", "J3Cub",
                                                  "t6texan2", "737")]


def _discrete(model, x, u):
    A, B = model.jacobians(x[None, :], u[None, :])
    At, _, Gt = discretize(np.asarray(A).reshape(1, len(x), len(x)),
                           np.asarray(B).reshape(1, len(x), 4), DT)
    return At[0], Gt[0]


@pytest.mark.parametrize("name, make", TRIMMED_MODELS, ids=[n for n, _ in TRIMMED_MODELS])
def test_the_augmented_model_is_detectable_at_the_trim(name, make):
    """rank [[I - A, -Bd], [C, Dd]] = n + nd (Pannocchia & Rawlings 2003), the
    controller's disturbances entering as a constant derivative offset (Bd = Gt Bd_c)
    and the controller given the 12 states (C = [I 0], Dd = 0)."""
    model, x, u = make()
    n = len(x)
    A_d, Gt = _discrete(model, x, u)
    Bd_d = Gt @ disturbance_matrix(n)
    C = np.eye(NX, n)
    r = detectability(A_d, Bd_d, C, np.zeros((NX, ND)))
    assert r["required"] == n + ND
    assert r["detectable"], r
    assert r["sigma_min_rel"] > 1e-6   # well inside the tolerance, not just past it
    # the observer's gamma is the same matrix's first 12 rows
    np.testing.assert_allclose(gamma_of(Gt, n), Bd_d[:NX])


@pytest.mark.parametrize("name, make", TRIMMED_MODELS, ids=[n for n, _ in TRIMMED_MODELS])
def test_the_rank_test_fails_where_it_must(name, make):
    """The designs the test must refuse: output disturbances on an integrating state
    (the position: nothing depends on it, so an offset there is indistinguishable
    from the state itself), and two disturbances on one row."""
    model, x, u = make()
    n = len(x)
    A_d, Gt = _discrete(model, x, u)
    C = np.eye(NX, n)
    for i in (XN, YE):
        Dd = np.zeros((NX, 1))
        Dd[i, 0] = 1.0
        r = detectability(A_d, np.zeros((n, 1)), C, Dd)
        assert not r["detectable"] and r["rank"] == n, r
    twice = Gt @ disturbance_matrix(n, rows=(VT, VT))
    r = detectability(A_d, twice, C, np.zeros((NX, 2)))
    assert not r["detectable"] and r["rank"] == n + 1, r
    # the altitude is an integrator too, coupled only through the air density: an
    # output disturbance there is near-undetectable (measured: its smallest singular
    # value 1000 times below that of the controller's design)
    Dd = np.zeros((NX, 1))
    Dd[H, 0] = 1.0
    weak = detectability(A_d, np.zeros((n, 1)), C, Dd)["sigma_min_rel"]
    ours = detectability(A_d, Gt @ disturbance_matrix(n), C, np.zeros((NX, ND)))
    assert weak < 1e-2 * ours["sigma_min_rel"]


def test_the_observer_finds_a_constant_offset_on_the_model_itself():
    """The 'plant' is the controller's model with a known derivative offset on every
    disturbed row; held at the trim's control, the observer's d converges to it."""
    model, x0, u = _cruise_trim("c172p")()
    d_true = np.array([0.05, math.radians(0.6), math.radians(-0.3), math.radians(2.0),
                       math.radians(-8.0), math.radians(1.0), 0.3])
    c_true = xdot_bias(d_true, np.zeros(2))
    obs = DisturbanceObserver(DT, 5.0)
    est = StateEstimator(model, DT, 3, disturbance=obs)
    A_d, Gt = _discrete(model, x0, u)
    est.gamma = gamma_of(Gt, NX)
    x = x0.copy()
    for _ in range(120):  # 60 s: the plant drifts away from the trim under the offset
        est.bias = xdot_bias(obs.d, np.zeros(2))
        y = est.update(x, u)
        est.accept(y)
        x = model.rollout(x, u[None, :], DT, 3, xdot_bias=c_true)[0][-1]
    err = np.abs(obs.d - d_true) / np.abs(d_true)
    assert np.all(err < 0.05), (obs.d, d_true)
    # without the disturbed rows' innovations there is nothing to fit: d stays 0
    still = DisturbanceObserver(DT, 5.0)
    assert not still.update(np.full(NX, np.nan))
    assert np.all(still.d == 0.0)


def test_the_observer_slows_in_gusts():
    obs = DisturbanceObserver(DT, 5.0)
    assert obs.time_constant_s(0.0) == obs.time_constant_s(0.05) == 5.0
    assert obs.time_constant_s(0.15) == pytest.approx(45.0)   # (0.15 / 0.05)^2 x 5 s
    assert obs.time_constant_s(10.0) == 300.0
    assert obs.time_constant_s(float("nan")) == 5.0


def _level(sensors="ideal", offset_free=True, payload=0.0, cg=0.0, seconds=150.0):
    doc = {"mission": "level", "initial": {"h_m": 1000, "vt_mps": 45, "psi_deg": 0},
           "sensors": sensors, "controller": {"offset_free": offset_free},
           "plant": {"payload_kg": payload, "cg_x_m": cg},
           "legs": [{"name": "hold", "setpoints": {"vt_mps": 45, "psi_deg": 0, "h_m": 1000},
                     "end": {"duration_s": seconds}}]}
    return parse_mission(doc, "level")


def _fly_with_step(mission, tmp_path, step_at_s=None, payload=150.0, cg=0.08):
    """Fly a mission period by period; load the plant at ``step_at_s``.

    Returns the times and the true h, vt errors.
    """
    ctl = make_controller(mission.settings)
    flight = Flight(mission, make_plant(tmp_path / ".jsbsim"), ctl, None)
    flight.start()
    flight.log = FlightLog(tmp_path, mission)
    t, eh, ev = [], [], []
    while True:
        active = flight.sense()
        if active is None:
            break
        flight.act(active)
        if step_at_s is not None and abs(flight.t_s - step_at_s) < 1e-6:
            flight.plant.loading.apply(payload, cg)
        t.append(flight.t_s)
        eh.append(flight.truth[H] - 1000.0)
        ev.append(flight.truth[VT] - 45.0)
        flight.plant.advance(flight.dt_s)
    flight.log.close()
    return np.array(t), np.array(eh), np.array(ev)


def test_a_payload_step_mid_flight_is_removed_within_60_s(tmp_path):
    """+150 kg and the CG 8 cm forward at 20 s, level at 1000 m and 45 m/s, ideal
    sensors: the altitude dips 5.8 m and from 60 s later stays within a millimetre
    (measured 0.0007 m, 0.00002 m/s); the paper's prediction model holds -6.5 m."""
    t, eh, ev = _fly_with_step(_level(), tmp_path / "of", step_at_s=20.0)
    # trimmed: only the model's own small mismatch to learn (measured 3.3 mm)
    assert np.max(np.abs(eh[t < 20.0])) < 7e-3
    assert np.min(eh[(t > 20) & (t < 40)]) < -0.5        # the step was felt
    late = t >= 80.0
    assert np.max(np.abs(eh[late])) <= 0.0015
    assert np.max(np.abs(ev[late])) <= 5e-5
    t, eh, ev = _fly_with_step(_level(offset_free=False), tmp_path / "paper", step_at_s=20.0)
    assert np.mean(eh[t >= 80.0]) < -6.0 and np.mean(ev[t >= 80.0]) > 0.6


def test_a_payload_step_with_realistic_sensors_is_removed_within_60_s(tmp_path):
    """The same step on the realistic sensors: from 60 s after it, the altitude is
    held as well as before it (measured: max 0.22 m in the 30 s before it, 0.43 m and
    0.09 m/s from 60 s after it, where the mean altitude error is 0.04 m)."""
    t, eh, ev = _fly_with_step(_level("realistic"), tmp_path, step_at_s=40.0)
    before = (t >= 10.0) & (t < 40.0)
    late = t >= 100.0
    assert np.max(np.abs(eh[late])) <= 0.85
    assert np.max(np.abs(ev[late])) <= 0.2
    assert abs(np.mean(eh[late])) <= 0.1    # no offset left: the mean is noise
    assert np.max(np.abs(eh[before])) <= 0.45


@pytest.mark.parametrize("payload, cg", [(-80.0, -0.13), (200.0, 0.18)])
def test_an_unknown_loading_leaves_no_steady_error(tmp_path, payload, cg):
    """Loaded from the start at the ends of the loading range: from 60 s on the
    truth is on the set point (ideal sensors: measured 0.0008 m, 0.00003 m/s), held
    by the disturbance estimate the log shows: a steady pitch acceleration against the
    CG's moment (measured +32.0 deg/s^2 with the CG 13 cm aft, -61.6 with it 18 cm
    forward and 200 kg more, -0.02 unloaded), inside its bound and not moving."""
    t, eh, ev = _fly_with_step(_level(payload=payload, cg=cg, seconds=90.0), tmp_path)
    late = t >= 60.0
    assert np.max(np.abs(eh[late])) <= 0.0016 and np.max(np.abs(ev[late])) <= 6e-5
    log = read_log(tmp_path / "flight.csv")
    q_dist = log["dist_q_dps2"][log["t_s"] >= 60.0]
    assert q_dist.size == np.count_nonzero(late)
    assert np.sign(np.mean(q_dist)) == -np.sign(cg)            # aft CG: nose-up
    assert 20.0 < abs(np.mean(q_dist)) < math.degrees(D_MAX[DISTURBED.index(Q)])
    assert np.ptp(q_dist) < 0.01 * abs(np.mean(q_dist))
