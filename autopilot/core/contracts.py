"""The messages between the flight's stages: what a leg asks of the controller."""

from dataclasses import dataclass
from enum import StrEnum
from typing import ClassVar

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


# Faults
# A mission's faults as typed commands (what fails, when, its parameters): the fault
# schedule publishes each at its moments (:class:`FaultPhase`) to the stages that
# subscribed to its kind, and each stage applies it itself (docs/faults.md).

class FaultKind(StrEnum):
    """What fails: the kinds a mission's ``faults:`` list names (its ``kind:`` key)."""

    ENGINE = "engine"
    JAM = "jam"
    SENSOR = "sensor"
    SOLVER = "solver"


class FaultPhase(StrEnum):
    """The moment of a fault a command is published at.

    ``START`` and ``END`` go to the stages where the fault lives (the plant, the
    actuators, the sensors, the guard around the controller); ``ANNOUNCE`` and
    ``UNANNOUNCE`` (its detection, ``announce_s`` later) to the controller and the
    sequencer, when they are told.
    """

    START = "start"
    END = "end"
    ANNOUNCE = "announce"
    UNANNOUNCE = "unannounce"


@dataclass(frozen=True, kw_only=True)
class FaultCommand:
    """One fault of a mission: which (``index``), when, and (subclasses) its parameters.

    Attributes
    ----------
    kind : FaultKind
        Each subclass's own (a class attribute).
    index : int
        Its place in the mission's ``faults:`` list.
    at_s : float
        Mission time it starts.
    for_s : float or None
        How long it lasts; None: to the end.
    announce_s : float or None
        How long after ``at_s`` the controller is told; None: never.
    """

    kind: ClassVar[FaultKind]
    index: int
    at_s: float
    for_s: float | None = None
    announce_s: float | None = None


@dataclass(frozen=True, kw_only=True)
class EngineFailure(FaultCommand):
    """The engine stops for good."""

    kind: ClassVar[FaultKind] = FaultKind.ENGINE


@dataclass(frozen=True, kw_only=True)
class InputJam(FaultCommand):
    """An input stuck at a value.

    Attributes
    ----------
    input_index : int
        The input (``autopilot.core.states`` THTL, DE, DA, DR).
    value : float
        Where it is stuck, in u's units (throttle 0..1, Stevens-Lewis degrees).
    """

    kind: ClassVar[FaultKind] = FaultKind.JAM
    input_index: int
    value: float


@dataclass(frozen=True, kw_only=True)
class SensorFailure(FaultCommand):
    """A sensor reads wrong: the sensor of a state, or a named sensor (and its axis).

    Attributes
    ----------
    mode : str
        ``"nan"``, ``"freeze"``, ``"bias"`` or (a named sensor) ``"lost"``.
    value : float or None
        Bias: the offset, SI (m, m/s, rad, rad/s, m/s^2).
    state : int or None
        The state whose sensor fails (``autopilot.core.states`` index); None when the
        fault names its sensor.
    sensor : str or None
        The named sensor (``gps``, ``pitot``, ``baro``, ``mag``, ``gyro``, ``accel``).
    axis : int or None
        The named sensor's component; None: all of it.
    """

    kind: ClassVar[FaultKind] = FaultKind.SENSOR
    mode: str
    value: float | None = None
    state: int | None = None
    sensor: str | None = None
    axis: int | None = None


@dataclass(frozen=True, kw_only=True)
class SolverFailure(FaultCommand):
    """Every QP of the controller fails."""

    kind: ClassVar[FaultKind] = FaultKind.SOLVER


@dataclass(frozen=True)
class FaultReaction:
    """What a stage did about a fault command, for the flight's events.

    Attributes
    ----------
    text : str
        Joined, in the order the stages subscribed, into the reaction of the command's
        event (a part that continues another starts with ``"; "``).
    target : str or None
        A new target for every leg from now on (a glide): an event of its own.
    """

    text: str = ""
    target: str | None = None
