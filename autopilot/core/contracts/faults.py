"""A mission's faults as typed commands (what fails, when, its parameters).

The fault schedule publishes each at its moments (:class:`FaultPhase`) to the stages
that subscribed to its kind, and each stage applies it itself (docs/faults.md).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import ClassVar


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
