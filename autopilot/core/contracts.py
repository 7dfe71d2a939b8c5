"""The messages between the flight's stages: what a leg asks of the controller."""

from dataclasses import dataclass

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
