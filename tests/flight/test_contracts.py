"""Every stage is what its contract in autopilot.core.contracts names: the controllers,
the plant, the sensors, the estimators, the sensing, the sequencer and the actuators
that fly, built as a flight builds them; and an object short of a member is not."""

import numpy as np
import pytest

from autopilot.apps.duel import make_named_controller
from autopilot.core import contracts as c
from autopilot.estimation import Estimator
from autopilot.flight.loop import make_plant
from autopilot.flight.sensing import IdealSensing, MeasuredState, RealSensing
from autopilot.flight.stages import Actuators
from autopilot.mission import Sequencer, load_mission
from autopilot.sensors import SensorSuite
from autopilot.sensors.ideal import IdealSensors

CLIMB = "missions/climb.yaml"


@pytest.fixture(scope="module")
def mission():
    from pathlib import Path

    return load_mission(Path(__file__).resolve().parents[2] / CLIMB)


@pytest.fixture(scope="module")
def plant(tmp_path_factory):
    p = make_plant(tmp_path_factory.mktemp("plant"))
    p.reset(h_m=1000.0, vt_mps=45.0)
    return p


@pytest.mark.parametrize("name", ["inl-mpc", "lmpc", "pid", "jsbsim-ap"])
def test_every_controller_is_a_controller(mission, tmp_path, name):
    ctl, own_plant = make_named_controller(name, mission, tmp_path)
    assert isinstance(ctl, c.Controller)
    qp = name in ("inl-mpc", "lmpc")
    assert ctl.solves_qps is qp and (ctl.model is not None) is qp
    assert ctl.follows_paths is (name != "jsbsim-ap")
    if own_plant is not None:
        assert isinstance(own_plant, c.Plant) and own_plant.can_jam is False


def test_a_controller_that_solves_no_qp_keeps_the_contracts_defaults(mission):
    pid, _ = make_named_controller("pid", mission)
    assert pid.fault_kinds == frozenset()            # not told: flies on as before
    assert pid.prepare(np.zeros(12), np.zeros(4), None) is None
    pid.set_wind(np.array([5.0, 0.0, 0.0]))          # no use for it
    pid.forget_plan()
    with pytest.raises(NotImplementedError, match="PIDAutopilot solves no QP"):
        pid.fallback_step(np.zeros(4), None, "solver fault")
    np.testing.assert_array_equal(pid.wind_ne_mps, np.zeros(2))   # its own estimate


def test_the_stages_of_a_flight_are_what_their_contracts_name(mission, plant):
    assert isinstance(plant, c.Plant) and plant.can_jam is True
    np.testing.assert_allclose(plant.wind_ned_mps(), np.zeros(3), atol=1e-9)   # calm air
    assert isinstance(IdealSensors(), c.Sensors)
    assert isinstance(SensorSuite("realistic"), c.Sensors)
    assert isinstance(MeasuredState(plant), c.Estimator) and MeasuredState.aid is None
    assert isinstance(Estimator("realistic"), c.Estimator)
    assert Estimator("realistic").aid == "model"
    assert isinstance(IdealSensing(plant), c.Sensing)
    assert isinstance(RealSensing(plant, mission), c.Sensing)
    seq = Sequencer(mission)
    seq.update(0.0, plant.state())
    assert isinstance(seq, c.Sequencer)
    assert isinstance(Actuators(plant, plant.u_min, plant.u_max), c.Actuators)


def test_the_ideal_estimate_is_the_reading_and_the_true_wind(plant):
    sensing = IdealSensing(plant)
    truth = plant.state()
    est = sensing.sense(0.0, truth, np.zeros(4))
    np.testing.assert_array_equal(est.x, truth)
    np.testing.assert_array_equal(est.wind_ned_mps, plant.wind_ned_mps())
    assert sensing.last_ms >= sensing.est_ms > 0.0


class _StepOnly:
    """A controller of the old duck-typed kind: only ``step``."""

    def step(self, x, u_prev, target):
        return np.zeros(4), c.StepDiagnostics()


def test_an_object_short_of_a_member_is_not_the_stage(plant):
    assert not isinstance(_StepOnly(), c.Controller)
    assert not isinstance(object(), c.Plant)
    assert not isinstance(IdealSensors(), c.Estimator)   # observe, not update

    class NoWind:
        def __getattr__(self, name):
            if name == "wind_ned_mps":
                raise AttributeError(name)
            return getattr(plant, name)
    assert not isinstance(NoWind(), c.Plant)


def _periods(mission, tmp_path, n):
    """A flight of the mission's stages, ``n`` periods flown; the flight and, per
    period, (the estimate's wind, the controller's, the sequencer's)."""
    from autopilot.flight.loop import Flight, controller_for
    from autopilot.record.log import FlightLog

    plant = make_plant(tmp_path / ".jsbsim", mission.aircraft, mission.configuration)
    flight = Flight(mission, plant, controller_for(mission), None)
    flight.start()
    flight.log = FlightLog(tmp_path, mission)
    winds = []
    for _ in range(n):
        active = flight.sense()
        winds.append((flight.estimate.wind_ned_mps[:2].copy(),
                      flight.controller.controller.wind_ne_mps,
                      flight.sequencer._wind.copy()))
        flight.act(active)
        plant.advance(flight.dt_s)
    flight.log.close()
    return flight, winds


def test_a_flight_on_real_sensors_has_one_wind_the_ekfs(tmp_path):
    """The controller's route wind and the sequencer's are the estimate's, each period."""
    from pathlib import Path

    mission = load_mission(Path(__file__).resolve().parents[2]
                           / "missions/routes/out-and-back.yaml")
    assert not mission.sensors.ideal
    flight, winds = _periods(mission, tmp_path, 8)
    assert flight.sensing.estimates_wind
    for est, ctl, seq in winds:
        np.testing.assert_array_equal(ctl, est)
        np.testing.assert_array_equal(seq, est)
    # the 10 m/s wind from the east (toward the west), as the EKF knows it
    np.testing.assert_allclose(winds[-1][0], [0.0, -10.0], atol=1.0)


def test_on_ideal_sensors_the_controller_steers_by_its_own_wind_not_the_truth(tmp_path):
    """The estimate's wind is the truth there; the route wind is estimated from the
    states (the controller's and the sequencer's: one wind for steering)."""
    import dataclasses
    from pathlib import Path

    from autopilot.sensors.config import sensor_config

    mission = load_mission(Path(__file__).resolve().parents[2]
                           / "missions/routes/out-and-back.yaml")
    mission = dataclasses.replace(mission, sensors=sensor_config("ideal"))
    flight, winds = _periods(mission, tmp_path, 8)
    assert not flight.sensing.estimates_wind
    for _, ctl, seq in winds:
        np.testing.assert_array_equal(seq, ctl)
    assert not np.array_equal(winds[-1][1], winds[-1][0])   # not read from the plant
    np.testing.assert_allclose(winds[-1][1], [0.0, -10.0], atol=0.5)


# -- the estimate guard: the stage between the estimator and the controller ----------

def _guarded_pair():
    """Two INL-MPCs of the C172 with the project's settings: one runs its guard
    itself, the other is run behind it as a flight runs it."""
    from autopilot.control.mpc import INLMPC, MPCSettings, Target
    from autopilot.model import model_for

    model = model_for("c172p")
    x, u = model.trim(vt_mps=45.0, h_m=1000.0)
    x, u = np.array(x, dtype=float), np.array(u, dtype=float)
    s = MPCSettings(hp=10, hc=8, max_iter=2)
    assert s.offset_free and s.sensor_checks
    target = Target(x_sp=np.array(x), q=np.zeros(12))
    target.x_sp[11] += 20.0                     # climb 20 m
    target.q[[0, 11]] = 10.0
    return INLMPC(model, s), INLMPC(model, s), model, x, u, target


def test_the_guard_is_a_stage_and_a_controller_without_one_takes_the_estimate(mission):
    from autopilot.estimation.guard import EstimateGuard

    solo, _, model, *_ = _guarded_pair()
    assert isinstance(solo.guard, EstimateGuard) and isinstance(solo.guard, c.Guard)
    assert solo.guard.offset_free and solo.guard.checks.model is solo.model
    pid, _ = make_named_controller("pid", mission)
    assert pid.guard is None
    assert not isinstance(object(), c.Guard)


def test_behind_the_flights_guard_inlmpc_flies_as_with_its_own(tmp_path):
    """The same steps, bit for bit, whether the controller runs its guard on a state
    array (used on its own) or is handed the guard's CheckedEstimate and reports back
    (in a flight); a NaN airspeed is flown on the prediction in both, and the
    disturbances the guard learns are the ones the step plans with."""
    solo, staged, model, x, u, target = _guarded_pair()
    guard = staged.guard
    for k in range(6):
        meas = x.copy()
        if k == 3:
            meas[0] = np.nan                        # the airspeed reads NaN
        u1, d1 = solo.step(meas, u, target)
        checked = guard.check(meas, u)
        assert isinstance(checked, c.CheckedEstimate)
        u2, d2 = staged.step(checked, u, target)
        guard.planned(d2)
        np.testing.assert_array_equal(u1, u2)
        np.testing.assert_array_equal(d1.x_pred, d2.x_pred)
        assert d1.sensor_flags == d2.sensor_flags == ({"vt": "nan"} if k == 3 else {})
        np.testing.assert_array_equal(d2.disturbance, checked.disturbance)
        assert d2.gamma.shape == (12, 7) and np.all(np.isfinite(d2.gamma))
        # the state planned from: as checked, and the engine lag's from the controller
        assert d2.x_planned.shape == (13,) and solo.nx == 13
        np.testing.assert_array_equal(d2.x_planned[:12], checked.x)
        if k == 3:
            assert np.isfinite(checked.x[0]) and abs(checked.x[0] - x[0]) < 0.5
        x = model.rollout(x, u2[None, :], 0.5, 3)[0][-1]
        u = u2
    assert np.any(guard.disturbance.d != 0.0)        # the model's own mismatch: none is
    np.testing.assert_array_equal(solo.guard.disturbance.d, guard.disturbance.d)


def test_after_a_step_without_a_plan_the_guard_takes_the_estimate_as_it_is():
    """A fallback reports no state it planned from: the guard keeps no prediction, so
    a jump it would have flown on the prediction is taken as given."""
    _, staged, model, x, u, target = _guarded_pair()
    guard = staged.guard
    guard.planned(staged.step(guard.check(x, u), u, target)[1])
    jumped = model.rollout(x, u[None, :], 0.5, 3)[0][-1]
    jumped[11] += 50.0                               # 50 m in one period
    assert guard.check(jumped.copy(), u).flags == {"h": "jump"}
    u_f, diag = staged.fallback_step(u, target, "solver fault (injected)")
    assert diag.fallback and diag.x_planned is None
    guard.planned(diag)
    checked = guard.check(jumped.copy(), u)
    assert checked.flags == {} and checked.x[11] == jumped[11]
