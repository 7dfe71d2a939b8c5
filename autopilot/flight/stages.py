"""The stages of one control period besides the plant, the sensing and the sequencer.

Each is a small object with one job (docs/design.md, "The flight pipeline");
:mod:`autopilot.flight.loop` composes them (the sensor and estimator stages are
:mod:`autopilot.flight.sensing`'s), and a fault acts in the stage where it lives
(each applies the fault commands of the kinds it subscribes to,
:mod:`autopilot.flight.faults`):

* :class:`Actuators`: what reaches the plant: the controller's command, a jammed input
  where it is stuck;
* :class:`GuardedController`: the controller, timed, behind its estimate guard (the
  checks on the estimate and the offset-free disturbances,
  :class:`autopilot.estimation.guard.EstimateGuard`), with an injected solver failure
  around it, the announcements of engine and jam faults passed on to a controller
  that takes them, and the safe attitude hold in a storm of failed steps
  (:mod:`autopilot.flight.safehold`).
"""

from __future__ import annotations

import time

import numpy as np

from autopilot.core.contracts import FaultKind, FaultPhase, FaultReaction
from autopilot.core.errors import AutopilotError
from autopilot.core.states import INPUT_NAMES
from autopilot.flight.safehold import SafeHold


class Actuators:
    """What reaches the plant: the commanded controls, a jammed input where it is stuck.

    Parameters
    ----------
    plant : autopilot.core.contracts.Plant
        The plant it drives (``apply(u)``).  A plant with ``can_jam = False`` moves its
        surfaces itself (a baseline's own autopilot) and refuses jams.
    u_min, u_max : (4,) arrays
        The aircraft's physical input ranges: where a jam may stick an input.
    """

    def __init__(self, plant, u_min, u_max):
        self.plant = plant
        self.u_min = np.asarray(u_min, dtype=float)
        self.u_max = np.asarray(u_max, dtype=float)
        self._jammed: dict[int, float] = {}

    #: the fault commands it applies (``autopilot.flight.faults.FaultSchedule``)
    fault_kinds = frozenset({FaultKind.JAM})

    def apply_fault(self, cmd, phase: FaultPhase, t_s: float) -> None:
        """A jam starts (its input sticks: :meth:`jam`) or ends (:meth:`unjam`).

        Parameters
        ----------
        cmd : autopilot.core.contracts.InputJam
        phase : autopilot.core.contracts.FaultPhase
            ``START`` or ``END``; the announcements are the controller's.
        t_s : float
            Mission time.
        """
        if phase is FaultPhase.START:
            self.jam(cmd.input_index, cmd.value)
        elif phase is FaultPhase.END:
            self.unjam(cmd.input_index)

    @property
    def can_jam(self) -> bool:
        """Whether the plant's surfaces follow these commands (so a jam can stick one)."""
        return bool(self.plant.can_jam)

    def jam(self, i: int, value: float) -> None:
        """Stick input ``i`` at ``value`` (u's units) from the next command on."""
        i, value = int(i), float(value)
        lo, hi = self.u_min[i], self.u_max[i]
        if not lo <= value <= hi:
            raise AutopilotError(f"jam {INPUT_NAMES[i]} at {value:g}: allowed {lo:g} to "
                                 f"{hi:g}")
        self._jammed[i] = value

    def unjam(self, i: int) -> None:
        """Free input ``i`` again."""
        self._jammed.pop(int(i), None)

    @property
    def jammed(self) -> dict:
        """The stuck inputs now: input index -> value."""
        return dict(self._jammed)

    def command(self, u) -> np.ndarray:
        """Send ``u`` to the plant, jammed inputs replaced; what the plant was sent.

        Parameters
        ----------
        u : (4,) array
            The controller's command [thtl, de_deg, da_deg, dr_deg].

        Returns
        -------
        (4,) array
            ``u`` as flown: the jammed inputs at their stuck values (the plant clips
            to its physical range as well).
        """
        u = np.asarray(u, dtype=float)
        if not self._jammed:
            self.plant.apply(u)
            return u
        flown = np.clip(u, self.u_min, self.u_max)
        for i, value in self._jammed.items():
            flown[i] = value
        self.plant.apply(flown)
        return flown


class GuardedController:
    """The controller stage: a timed step behind the estimate guard, and an injected
    solver failure around it.

    A controller with a :attr:`guard` (``Controller.guard``: INL-MPC's) is handed the
    guard's :class:`autopilot.core.contracts.CheckedEstimate` of the estimate, not the
    estimate, and the guard the step's diagnostics afterwards (``Guard.planned``:
    the state the controller planned from, its bias, its linearization's gamma; a
    fallback's none).  While a solver fault lasts the guard checks nothing (no
    step plans from an estimate) and forgets its prediction.

    While :attr:`failing` is set, a controller that solves QPs (``solves_qps``) flies
    its own fallback every step (``fallback_step``: the previous plan's next control
    within the bounds, flagged), as if each QP had failed.  It also gets the safe attitude
    hold (:class:`autopilot.flight.safehold.SafeHold`): past 3 failed steps in a row,
    injected or not, the hold's control is flown until a step's QP solves.

    Parameters
    ----------
    controller : autopilot.core.contracts.Controller
        ``fault_kinds`` and ``apply_fault(cmd, phase, t_s)`` where it is told of faults
        (the announcements of engine and jams).
    """

    def __init__(self, controller):
        self.controller = controller
        self.failing = False
        # the kinds of fault the controller is told of (none: a baseline)
        self._told = frozenset(controller.fault_kinds)
        self.last_ms = 0.0
        self.hold = SafeHold(controller.s) if self.can_fail else None
        #: the estimate guard run in front of the controller (None: it has none)
        self.guard = controller.guard

    @property
    def can_fail(self) -> bool:
        """Whether the controller solves QPs that an injected fault can fail."""
        return bool(self.controller.solves_qps)

    @property
    def told(self) -> bool:
        """Whether the controller is told of announced faults."""
        return bool(self._told)

    @property
    def fault_kinds(self) -> frozenset:
        """The solver fault, and the kinds of fault the controller is told of."""
        return frozenset({FaultKind.SOLVER, *self._told})

    def apply_fault(self, cmd, phase: FaultPhase, t_s: float) -> FaultReaction | None:
        """A solver fault starts or ends here; an announcement goes to the controller.

        Parameters
        ----------
        cmd : autopilot.core.contracts.FaultCommand
        phase : autopilot.core.contracts.FaultPhase
        t_s : float
            Mission time.

        Returns
        -------
        autopilot.core.contracts.FaultReaction or None
            What changed, for the flight's events.
        """
        if cmd.kind is FaultKind.SOLVER:
            failing = phase is FaultPhase.START
            if not self.can_fail:
                return FaultReaction("the controller solves no QP: nothing to fail")
            self.failing = failing
            return FaultReaction("every step is a flagged fallback" if failing else
                                 "the controller solves its QPs again")
        if phase in (FaultPhase.ANNOUNCE, FaultPhase.UNANNOUNCE):
            return self.controller.apply_fault(cmd, phase, t_s)
        return None

    def set_wind(self, wind_ned_mps) -> None:
        """Hand the controller the estimate's wind (one that has no use for it ignores it)."""
        self.controller.set_wind(wind_ned_mps)

    def step(self, x, u_prev, target):
        """One controller step (or its fallback while failing); ``last_ms`` its time.

        Parameters
        ----------
        x : (12,) array
            The state estimate.
        u_prev : (4,) array
            The control applied now.
        target : autopilot.core.contracts.Target

        Returns
        -------
        u : (4,) array
        diag : StepDiagnostics
        """
        t0 = time.perf_counter()
        if self.failing and self.can_fail:
            out = self.controller.fallback_step(u_prev, target,
                                                "solver fault (injected): no QP solved")
        elif self.guard is not None:
            out = self.controller.step(self.guard.check(x, u_prev), u_prev, target)
        else:
            out = self.controller.step(x, u_prev, target)
        if self.guard is not None:
            self.guard.planned(out[1])
        if self.hold is not None:
            u, diag = out
            out = self.hold.apply(x, u_prev, target, u, diag), diag
            if self.hold.holding:
                # the replayed plan is stale: the next solved step starts from u held
                self.controller.forget_plan()
        self.last_ms = (time.perf_counter() - t0) * 1e3
        return out
