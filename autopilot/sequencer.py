"""The leg sequencer: walks a mission's legs, switching on their end conditions.

Each control step :class:`Sequencer` gets the mission time and the plant state and
returns the leg to fly (an :class:`ActiveLeg` with the controller's target), recording
what happened on each leg (:class:`LegRecord`) for the summary.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from autopilot.mpc.settings import MPCSettings
from autopilot.mpc.target import Target
from autopilot.states import (
    INPUT_NAMES,
    NX,
    PSI,
    STATE_INDEX,
    STATE_NAMES,
    STATE_USER_UNIT,
    to_user_units,
    wrap_2pi,
    wrap_pi,
)

if TYPE_CHECKING:
    from autopilot.mission import Leg, Mission


def apply_bounds(base_lo, base_hi, overrides, names):
    """Bound vectors ``base_lo, base_hi`` with the named ``overrides`` {name: (lo, hi)}."""
    lo, hi = np.array(base_lo, dtype=float), np.array(base_hi, dtype=float)
    for n, (a, b) in overrides.items():
        lo[names.index(n)], hi[names.index(n)] = a, b
    return lo, hi




@dataclass
class ActiveLeg:
    """A leg being flown: its resolved set points and the controller target.

    Attributes
    ----------
    index : int
    leg : Leg
    t_start_s : float
    x_sp : (12,) array
        Absolute set points (state units); only ``held`` states matter.
    held : tuple of str
    target : Target
    """

    index: int
    leg: Leg
    t_start_s: float
    x_sp: np.ndarray
    held: tuple
    target: Target


@dataclass
class LegRecord:
    """What happened on a leg, for the summary.

    Attributes
    ----------
    index, name : int, str
    t_start_s, t_end_s : float
        Mission time; ``t_end_s`` is None while the leg flies.
    ended_by : str
        ``"duration"``, ``"settled"``, ``"max_s"``; or how the flight stopped
        (``"plant_health"``, ``"interrupted"``, ``"error"``).
    settled : bool or None
        None when the leg has no settled condition.
    settled_at_s : float or None
        Time since the leg's start when the named states entered the tolerance band
        they then stayed in for ``for_s``.
    x_sp : dict of str to float
        Resolved set points in user units, keyed like log columns (``h_sp_m``).
    """

    index: int
    name: str
    t_start_s: float
    t_end_s: float | None = None
    ended_by: str = ""
    settled: bool | None = None
    settled_at_s: float | None = None
    x_sp: dict = field(default_factory=dict)


def setpoint_column(state: str) -> str:
    """Log column of a state's set point, e.g. ``"h"`` -> ``"h_sp_m"``."""
    return f"{state}_sp_{STATE_USER_UNIT[state]}"


#: a leg with a bank set point gets a bank limit at least this far beyond it, deg
BANK_LIMIT_MARGIN_DEG = 5.0


def bank_limit(leg: Leg, settings: MPCSettings) -> float | None:
    """The default bank limit of a leg, rad (None: none applies).

    ``settings.bank_limit_deg`` (0: none) for a leg whose mission and leg bound no
    bank angle themselves; at least |bank set point| + 5 deg for a leg holding one.
    """
    i = STATE_INDEX["phi"]
    explicit = (np.isfinite(settings.x_min[i]) or np.isfinite(settings.x_max[i])
                or "phi" in leg.x_bounds)
    if settings.bank_limit_deg <= 0 or explicit:
        return None
    lim = np.radians(settings.bank_limit_deg)
    if "phi" in leg.setpoints:
        lim = max(lim, abs(leg.setpoints["phi"]) + np.radians(BANK_LIMIT_MARGIN_DEG))
    return float(lim)


def make_target(leg: Leg, x_sp: np.ndarray, settings: MPCSettings) -> Target:
    """Build the controller target of a leg (SI, radians).

    The leg's own bounds override the mission's; a leg the mission and the leg leave
    without a bank bound gets the default bank limit (:func:`bank_limit`).
    """
    q = np.zeros(NX)
    for n, w in leg.q.items():
        q[STATE_INDEX[n]] = w
    x_typ = None
    if leg.typical:
        x_typ = np.array(settings.x_typ, dtype=float)
        for n, v in leg.typical.items():
            x_typ[STATE_INDEX[n]] = v
    kw = {}
    if leg.u_bounds:
        kw["u_min"], kw["u_max"] = apply_bounds(settings.u_min, settings.u_max,
                                                 leg.u_bounds, INPUT_NAMES)
    if leg.udot_bounds:
        kw["udot_min"], kw["udot_max"] = apply_bounds(settings.udot_min, settings.udot_max,
                                                       leg.udot_bounds, INPUT_NAMES)
    x_bounds = dict(leg.x_bounds)
    lim = bank_limit(leg, settings)
    if lim is not None:
        x_bounds["phi"] = (-lim, lim)
    if x_bounds:
        kw["x_min"], kw["x_max"] = apply_bounds(settings.x_min, settings.x_max,
                                                 x_bounds, STATE_NAMES)
    r = None if leg.r is None else np.array(leg.r, dtype=float)
    return Target(x_sp=np.array(x_sp, dtype=float), q=q, r=r, x_typ=x_typ, **kw)


def state_errors(x: np.ndarray, x_sp: np.ndarray, states) -> dict:
    """Errors x - x_sp of the named states, heading wrapped to (-pi, pi]."""
    out = {}
    for n in states:
        i = STATE_INDEX[n]
        e = float(x[i] - x_sp[i])
        out[n] = float(wrap_pi(e)) if i == PSI else e
    return out


class Sequencer:
    """Walks a mission's legs, switching on their end conditions.

    Call :meth:`update` once per control step with the mission time and the plant
    state; it returns the leg to fly from that time, or None when the mission is over.

    Parameters
    ----------
    mission : Mission
    """

    #: slack on time comparisons, seconds (control steps are floating-point sums)
    EPS_S = 1e-6

    def __init__(self, mission: Mission):
        self.mission = mission
        self.records: list[LegRecord] = []
        self.active: ActiveLeg | None = None
        self.done = False
        self._in_band_since: float | None = None

    def update(self, t_s: float, x: np.ndarray) -> ActiveLeg | None:
        """Advance the sequencer to time ``t_s`` with state ``x``.

        Parameters
        ----------
        t_s : float
            Mission time, seconds since the start of the first leg.
        x : (12,) array
            Plant state (SI, radians).

        Returns
        -------
        ActiveLeg or None
            The leg in force from ``t_s`` on; None once the last leg has ended.
        """
        if self.done:
            return None
        if self.active is None:
            self._start(0, t_s, x)
        # a leg may end the instant it starts only on an already-met zero-length hold;
        # loop so consecutive legs that end at once are all recorded in order
        while True:
            ended_by = self._check_end(t_s, x)
            if ended_by is None:
                return self.active
            self._finish(t_s, ended_by)
            nxt = self.active.index + 1
            if nxt >= len(self.mission.legs):
                self.done = True
                self.active = None
                return None
            self._start(nxt, t_s, x)

    def stop(self, t_s: float, reason: str) -> None:
        """End the flight early (plant health, interrupt): close the active leg."""
        if self.active is not None and not self.done:
            self._finish(t_s, reason)
            self.active = None
        self.done = True

    # -- internals ---------------------------------------------------------------
    def _start(self, index: int, t_s: float, x: np.ndarray) -> None:
        leg = self.mission.legs[index]
        x_sp = np.array(x, dtype=float)  # states without a set point: irrelevant (q=0)
        for n, v in leg.setpoints.items():
            x_sp[STATE_INDEX[n]] = v
        if leg.psi_relative_rad is not None:
            x_sp[PSI] = wrap_2pi(float(x[PSI]) + leg.psi_relative_rad)
        held = leg.held_states
        target = make_target(leg, x_sp, self.mission.settings)
        self.active = ActiveLeg(index=index, leg=leg, t_start_s=float(t_s), x_sp=x_sp,
                                held=held, target=target)
        rec = LegRecord(index=index, name=leg.name, t_start_s=float(t_s),
                        settled=(False if leg.end.settled is not None else None),
                        x_sp={setpoint_column(n): float(to_user_units(n, x_sp[STATE_INDEX[n]]))
                              for n in held})
        self.records.append(rec)
        self._in_band_since = None

    def _check_end(self, t_s: float, x: np.ndarray) -> str | None:
        a = self.active
        end = a.leg.end
        elapsed = t_s - a.t_start_s
        rec = self.records[-1]
        if end.settled is not None and not rec.settled:
            errs = state_errors(x, a.x_sp, end.settled.tolerances)
            inside = all(abs(errs[n]) <= tol for n, tol in end.settled.tolerances.items())
            if not inside:
                self._in_band_since = None
            else:
                if self._in_band_since is None:
                    self._in_band_since = t_s
                if t_s - self._in_band_since >= end.settled.for_s - self.EPS_S:
                    rec.settled = True
                    rec.settled_at_s = self._in_band_since - a.t_start_s
                    if end.ends_on_settled:
                        return "settled"
        if end.duration_s is not None and elapsed >= end.duration_s - self.EPS_S:
            return "duration"
        if end.duration_s is None and elapsed >= end.max_s - self.EPS_S:
            return "max_s"
        return None

    def _finish(self, t_s: float, ended_by: str) -> None:
        rec = self.records[-1]
        rec.t_end_s = float(t_s)
        rec.ended_by = ended_by
