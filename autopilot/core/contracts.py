"""The contracts between the flight's stages: the messages they pass and what each is.

Every stage package (plant, sensors, estimation, control, mission) imports its
contracts from here, and the flight (:mod:`autopilot.flight.loop`) calls only what
they name (docs/development.md, "The stage contracts").  One control period::

    Plant.state() -> truth -> Sensors.observe -> Estimator.update -> Estimate
    Sequencer.update(t, Estimate.x, wind) -> the leg's Target
    Controller.step(Estimate.x, u, Target) -> (u, StepDiagnostics)
    Actuators.command(u) -> Plant.apply -> Plant.advance(dT)

The messages:

* :class:`Target`: what a leg asks of the controller (set point, weights, bounds,
  path);
* :class:`Estimate`: what the estimator gives the sequencer and the controller for a
  period (the state, the wind, the estimator's flags);
* :class:`StepDiagnostics`: the controller's report of one step (its solver's status,
  its plan, its timing), logged and judged.

The stages, as :class:`typing.Protocol` classes (structural: a stage satisfies one by
having its members; a controller may also subclass :class:`Controller` to take its
defaults for what it does not do): :class:`Plant`, :class:`Sensors`,
:class:`Estimator`, :class:`Sensing` (the two composed, as the flight drives them),
:class:`Sequencer`, :class:`Controller` and :class:`Actuators`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np

from autopilot.core.errors import AutopilotError
from autopilot.core.states import NU, NX


@dataclass
class Target:
    """The set point, weights and bounds of the current leg (SI / radians).

    Attributes
    ----------
    x_sp : (12,) array
        Set point of every state; only the states with ``q > 0`` matter.
    q : (12,) array
        Q weights per state (the paper's eq. 41's Q(i,i)); 0 leaves a state free.
    r : (4,) array or None
        R weights per input (the paper's eq. 32's R(i,i)); None: the controller's
        ``r_default``.
    x_typ : (12,) array
        Typical deviations (the paper's eq. 41), in the state's own units (radians
        for angles). Must be positive wherever ``q > 0``.
    u_min, u_max, udot_min, udot_max : (4,) arrays or None
        Input and input-rate bound overrides; None keeps the controller's.
    x_min, x_max : (12,) arrays or None
        State bound overrides (use -inf/+inf for unbounded); None keeps the
        controller's.
    guard : tuple of int
        States whose bound on the set point's far side is an overshoot guard
        (``autopilot.mission.targets.speed_guard``): the controller widens it by the
        gusts it measures, since a band narrower than the turbulence cannot be held.
    path : autopilot.guidance.path.Path or None
        A route leg's path: the predicted cross-track and course errors against it
        are weighted (``autopilot.control.mpc.pathcost``); None: no path (a set-point leg).
    """

    x_sp: np.ndarray
    q: np.ndarray
    r: np.ndarray | None = None
    x_typ: np.ndarray | None = None
    u_min: np.ndarray | None = None
    u_max: np.ndarray | None = None
    udot_min: np.ndarray | None = None
    udot_max: np.ndarray | None = None
    x_min: np.ndarray | None = None
    x_max: np.ndarray | None = None
    guard: tuple = ()
    path: object | None = None

    def __post_init__(self):
        self.x_sp = np.asarray(self.x_sp, dtype=float).reshape(NX)
        self.q = np.asarray(self.q, dtype=float).reshape(NX)
        if self.r is not None:
            self.r = np.asarray(self.r, dtype=float).reshape(NU)
        if self.x_typ is not None:
            self.x_typ = np.asarray(self.x_typ, dtype=float).reshape(NX)
        self.validate()

    def validate(self) -> None:
        """Raise AutopilotError naming the first field that would poison the QP.

        A NaN set point or weight would silently drop a state from the cost, and a
        zero typical deviation would make an infinite weight or switch a bound off.
        """
        def bad(name, allowed):
            raise AutopilotError(f"controller target '{name}' = {getattr(self, name)!r}: "
                                 f"allowed {allowed}")
        if not np.all(np.isfinite(self.x_sp)):
            bad("x_sp", "finite set points")
        if not np.all(np.isfinite(self.q)) or np.any(self.q < 0):
            bad("q", "finite weights >= 0")
        if self.r is not None and (not np.all(np.isfinite(self.r)) or np.any(self.r < 0)):
            bad("r", "finite weights >= 0")
        if self.x_typ is not None and not np.all(self.x_typ > 0):
            bad("x_typ", "positive typical deviations (no NaN)")
        for name in ("u_min", "u_max", "udot_min", "udot_max", "x_min", "x_max"):
            v = getattr(self, name)
            if v is not None and np.any(np.isnan(np.asarray(v, dtype=float))):
                bad(name, "numbers or +-inf (no NaN)")


@dataclass
class StepDiagnostics:
    """The controller's report of one step (all times in milliseconds of wall time).

    Every controller returns one with its control; one that solves no QP (the PID,
    JSBSim's autopilot) fills ``iterations``, ``qp_status`` (its name) and
    ``t_total_ms`` and leaves the rest at their defaults.

    Attributes
    ----------
    iterations : int
        Iterations of Table 1 used.
    norms : list of float
        The convergence norm after each iteration.
    qp_status : str
        OSQP's status of the last QP ("solved", ...).
    qp_iter : int
        OSQP iterations of the last QP (sum over the step in ``qp_iter_total``, one
        entry per QP solved in ``qp_iters``).
    cost : float
        The last QP's cost at its optimum (state and rate terms, without the slack
        penalty).
    x_pred : (hp+1, 12) array
        The linear prediction (eq. 16) of the returned plan from x0; for a damped
        line-search step, the same blend of the QP's prediction and the reference.
    u_plan : (hp, 4) array
        The plan U_p* (u^1 .. u^hp).
    slack_max : float
        Largest state-bound slack, in typical deviations (0 when no bound binds).
    cost_nonlinear : float
        The cost of the applied plan evaluated on the nonlinear rollout (with the
        line search; NaN without).
    step_sizes : list of float
        The line search's step per iteration that needed it (1, 0.5, 0.25). If no
        step lowered the nonlinear cost, the least bad of them is taken anyway
        (holding a stale plan would not react at all).
    fallback : bool
        True when no QP solved and the previous plan's next control was used.
    budget_stop : bool
        True when ``time_budget_ms`` cut the step's iterations short.
    sensor_flags : dict of str to str
        States the estimator did not take as measured, and why (``nan``, ``jump``,
        ``frozen``): they were flown on the model's prediction.
    disturbance : (7,) array or None
        The offset-free controller's disturbance estimate the step planned with
        (``autopilot.control.mpc.disturbance.DISTURBED`` order, SI); None without.
    t_rollout_ms, t_linearize_ms, t_condense_ms, t_qp_ms, t_total_ms : float
        Wall time split; the total covers the whole step, all iterations.
    """

    iterations: int = 0
    norms: list = field(default_factory=list)
    qp_status: str = ""
    qp_iter: int = 0
    qp_iter_total: int = 0
    qp_iters: list = field(default_factory=list)
    cost: float = float("nan")
    x_pred: np.ndarray | None = None
    u_plan: np.ndarray | None = None
    slack_max: float = 0.0
    cost_nonlinear: float = float("nan")
    step_sizes: list = field(default_factory=list)
    fallback: bool = False
    budget_stop: bool = False
    sensor_flags: dict = field(default_factory=dict)
    disturbance: np.ndarray | None = None
    t_rollout_ms: float = 0.0
    t_linearize_ms: float = 0.0
    t_condense_ms: float = 0.0
    t_qp_ms: float = 0.0
    t_total_ms: float = 0.0


@dataclass(frozen=True)
class Estimate:
    """What the estimator gives the controller for one control period.

    Attributes
    ----------
    t_s : float
        The time it describes (the newest IMU sample; the period's end).
    x : numpy.ndarray, shape (12,)
        [vt, alpha, beta, phi, theta, psi, p, q, r, xN, yE, h] (``autopilot.core.states``;
        psi in [0, 2 pi)); NaN before the alignment.
    wind_ned_mps : numpy.ndarray, shape (3,)
        The wind estimate, north, east, down (down: the vertical gust estimate).
    p_diag : numpy.ndarray, shape (20,)
        The error covariance's diagonal, in
        ``autopilot.estimation.layout.ERROR_STATE_NAMES`` order (SI,
        rad); zeros for ideal sensors.
    gyro_bias_rps, accel_bias_mps2 : numpy.ndarray, shape (3,)
        The bias estimates.
    baro_bias_m : float
        The barometric altitude's estimated offset.
    lift_bias_mps2 : float
        The normal specific force the model misses (a payload it does not know).
    gust_mps : float
        The turbulence level the filter has adapted to (1-sigma of the vertical
        gust, m/s: ~0.05 in calm air, ~1.5 in severity-3 turbulence).
    flags : dict
        Sensor name (``autopilot.estimation.layout.SENSOR_NAMES``) -> its status when not ``ok``:
        ``nan``, ``frozen``, ``inconsistent`` (not fused) or ``lost`` (no samples).
    flagged_since_s : dict
        Sensor name -> the time its current flag was raised.
    """

    t_s: float
    x: np.ndarray
    wind_ned_mps: np.ndarray
    p_diag: np.ndarray
    gyro_bias_rps: np.ndarray = field(default_factory=lambda: np.zeros(3))
    accel_bias_mps2: np.ndarray = field(default_factory=lambda: np.zeros(3))
    baro_bias_m: float = 0.0
    lift_bias_mps2: float = 0.0
    gust_mps: float = 0.0
    flags: dict = field(default_factory=dict)
    flagged_since_s: dict = field(default_factory=dict)


# -- the stages -----------------------------------------------------------------------

@runtime_checkable
class Plant(Protocol):
    """The simulated aircraft (:class:`autopilot.plant.JSBSimPlant`): the truth.

    Attributes
    ----------
    t_s : float
        Simulation time now, s.
    dt_s : float
        Its own integration step, s (the pacing's unit).
    u_min, u_max : (4,) arrays
        The physical input ranges (where a jam may stick an input).
    can_jam : bool
        Whether its surfaces follow the commanded controls; False for a plant whose
        own autopilot moves them (a jam fault is then refused).
    """

    t_s: float
    dt_s: float
    u_min: np.ndarray
    u_max: np.ndarray
    can_jam: bool

    def reset(self, **initial) -> np.ndarray:
        """Reset and trim at the mission's initial condition; the true state."""

    def trim_controls(self) -> np.ndarray:
        """The trimmed controls (4,) the flight starts from."""

    def state(self) -> np.ndarray:
        """The true 12-state now (SI, radians)."""

    def wind_ned_mps(self) -> np.ndarray:
        """The true wind the aircraft is in now (north, east, down, m/s; toward)."""

    def controls(self) -> np.ndarray:
        """The control surfaces as they are now (4,)."""

    def commanded(self) -> np.ndarray:
        """The controls last sent (4,)."""

    def apply(self, u) -> tuple:
        """Command the controls ``u`` (held until the next call); the inputs clipped."""

    def advance(self, seconds: float, u=None) -> np.ndarray:
        """Run the simulation ``seconds`` on; the true state at the end."""

    def fail_engine(self) -> None:
        """Stop the engine for good (an engine fault)."""

    def enable_csv_log(self, path, rate_hz: float | None = None):
        """Write the simulator's own log to ``path``."""

    def enable_flightgear(self, host: str = "localhost", port: int = 5550,
                          rate_hz: float = 60.0) -> None:
        """Stream the flight to FlightGear at ``host:port``."""


@runtime_checkable
class Sensors(Protocol):
    """The sensor stage: a period's truth -> its measurements.

    :class:`autopilot.sensors.ideal.IdealSensors` reads the true state (a failed
    sensor reads wrong); :class:`autopilot.sensors.SensorSuite` samples every JSBSim
    step's truth at each sensor's rate, with its noise and faults.
    """

    def reset(self) -> None:
        """Forget every sample and fault state (a new flight)."""

    def observe(self, truth):
        """The period's measurements from the period's truth."""


@runtime_checkable
class Estimator(Protocol):
    """The estimator stage: measurements -> the period's :class:`Estimate`.

    Attributes
    ----------
    aid : str or None
        The estimator's aerodynamic aid (``model``, ``zero-beta``, ``none``: the
        summary's ``sensors.estimator``); None where the estimate is the measurement.
    """

    aid: str | None

    def reset(self) -> None:
        """Forget the estimate (a new flight)."""

    def update(self, measurements, u_applied) -> Estimate:
        """The estimate at the end of the period the measurements cover."""


@runtime_checkable
class Sensing(Protocol):
    """The sensor and estimator stages composed, as the flight drives them
    (:mod:`autopilot.flight.sensing`).

    Attributes
    ----------
    sensors : Sensors
    estimator : Estimator
    last_ms, est_ms : float
        The wall time of the last period's sensing (both stages) and of its
        estimator alone (the log's ``est_ms``).
    true_wind : (3,) array
        The true wind now (north, east, down, m/s), for the log.
    estimates_wind : bool
        True: the estimate's wind is estimated from the sensors (the EKF's wind
        state) and is the flight's one wind: the controller flies in it (route legs
        too) and the sequencer plans route turns in it.  False (ideal sensors): the
        estimate's wind is the truth, which no stage may steer by; the controller
        estimates the wind of its route legs from the states it is given
        (:class:`autopilot.estimation.wind.WindEstimator`).
    """

    sensors: Sensors
    estimator: Estimator
    last_ms: float
    est_ms: float
    true_wind: np.ndarray
    estimates_wind: bool

    def start(self, truth, u) -> Estimate:
        """The first estimate, before the clock starts."""

    def sense(self, t_s: float, truth, u_applied) -> Estimate:
        """This period's estimate."""

    def fail(self, fault, truth) -> None:
        """A sensor fault starts."""

    def repair(self, fault) -> None:
        """A sensor fault ends."""


@runtime_checkable
class Sequencer(Protocol):
    """The mission stage (:class:`autopilot.mission.Sequencer`): legs, their ends, the
    reactions to announced faults.

    Attributes
    ----------
    target : Target
        The active leg's target as flown now.
    records : list
        One record per leg started (:class:`autopilot.mission.sequencer.LegRecord`).
    """

    target: Target
    records: list

    def update(self, t_s: float, x: np.ndarray, wind_ne=None):
        """Advance to ``t_s`` with the estimate ``x`` and the wind (north, east) the
        route turns are planned in; the active leg, or None when the mission is over."""

    def stop(self, t_s: float, reason: str) -> None:
        """End the flight early: close the active leg."""

    def engine_failed(self, t_s: float, psi_rad: float, vt_mps: float | None = None) -> str:
        """An engine failure was announced: glide from now on; what the target does."""

    def jammed(self, name: str, value: float | None) -> None:
        """A surface jam was announced (``value``) or is over (None)."""

    def glide_report(self) -> dict | None:
        """The summary's ``glide`` entry (None without a glide)."""


@runtime_checkable
class Actuators(Protocol):
    """What reaches the plant (:class:`autopilot.flight.stages.Actuators`).

    Attributes
    ----------
    can_jam : bool
        Whether an input can be stuck (the plant's surfaces follow the commands).
    """

    can_jam: bool

    def command(self, u) -> np.ndarray:
        """Send ``u`` to the plant; what was flown (jammed inputs at their values)."""

    def jam(self, i: int, value: float) -> None:
        """Stick input ``i`` at ``value``."""

    def unjam(self, i: int) -> None:
        """Free input ``i``."""


@runtime_checkable
class Controller(Protocol):
    """The controller stage: the estimate and the target -> the next control.

    The flight calls only these members, and hands the controller the estimate's
    wind (:meth:`set_wind`) each period before the sequencer plans in
    :attr:`wind_ne_mps`.  INL-MPC and the linear MPC
    (:mod:`autopilot.control.mpc`) implement every one; a controller that solves no
    QP (:mod:`autopilot.control.baselines`) subclasses this class and keeps the
    defaults below for what it does not do: no prediction model, no QP to fail, no
    plan to forget, no preparation, no use for the estimate's wind, and no fault it
    can be told of.

    Attributes
    ----------
    model : object or None
        Its prediction model (the estimator's aerodynamic aid uses its forces);
        None without one.
    s : object or None
        Its settings (``MPCSettings``: the control period and the default input
        bounds, which the safe attitude hold flies within); None without.
    follows_paths : bool
        Whether it flies route legs (a path); False: headings only.
    solves_qps : bool
        Whether its steps solve QPs that an injected solver fault can fail
        (:meth:`fallback_step`), and the safe attitude hold then applies.
    """

    model: object | None = None
    s: object | None = None
    follows_paths: bool = True
    solves_qps: bool = False

    def step(self, x, u_prev, target: Target) -> tuple[np.ndarray, StepDiagnostics]:
        """One control step from the estimate ``x`` and the control applied now."""
        raise NotImplementedError

    def fallback_step(self, u_prev, target: Target,
                      status: str) -> tuple[np.ndarray, StepDiagnostics]:
        """A step without a QP (an injected solver fault): only where ``solves_qps``."""
        raise NotImplementedError(f"{type(self).__name__} solves no QP: no fallback step")

    def prepare(self, x0, u_prev, target: Target) -> StepDiagnostics | None:
        """The first step's one-time work before the clock starts (default: none)."""
        return None

    def set_wind(self, wind_ned_mps) -> None:
        """The wind the estimate comes with (north, east, down; default: not used)."""

    def use_estimated_wind(self) -> None:
        """The flight's estimate carries a wind estimated from the sensors
        (``Sensing.estimates_wind``): fly in the wind :meth:`set_wind` hands over,
        route legs too, and report it as :attr:`wind_ne_mps`, instead of estimating
        one's own (default: nothing to change)."""

    def forget_plan(self) -> None:
        """Drop the plan the next step would start from (default: it keeps none)."""

    def announce(self, kind: str, input_index: int | None = None,
                 value: float | None = None) -> str | None:
        """A detected fault (``engine``, ``jam``, ``unjam``): what the controller
        changed, or None when it is not told (the default: it flies on as before)."""
        return None

    @property
    def wind_ne_mps(self) -> np.ndarray | None:
        """Its wind estimate (north, east), m/s, the sequencer plans route turns in;
        None without one."""
        return None
