"""The estimate guard: the stage between the estimator and the controller.

Every control step it checks the estimate against the controller's own model
(:class:`autopilot.estimation.checks.StateEstimator`: a state that reads NaN, jumps
or freezes is flown on the model's prediction, the air data are blended in gusts),
and it owns the offset-free disturbances (:class:`autopilot.estimation.disturbance.
DisturbanceObserver`), which the same innovations feed.  One period::

    checked = guard.check(estimate.x, u_applied)     -> CheckedEstimate
    u, diag = controller.step(checked, u_applied, target)
    guard.planned(diag)    the state it planned from, its bias, its gamma

The guard predicts with the controller's model and learns from what the controller
reports back (the model's state it planned from, the derivative offset it predicted
with, the linearization's gamma: :class:`autopilot.core.contracts.StepDiagnostics`),
so it is built from the controller's model and settings: :meth:`EstimateGuard.for_settings`.
A controller given a plain state array instead of a
:class:`autopilot.core.contracts.CheckedEstimate` runs its guard itself, before and
after its step (INL-MPC used on its own: the same checks, the same arithmetic).
"""

from __future__ import annotations

import numpy as np

from autopilot.core.contracts import CheckedEstimate, StepDiagnostics
from autopilot.estimation.checks import StateEstimator
from autopilot.estimation.disturbance import DisturbanceObserver


class EstimateGuard:
    """The checks on the estimate and the offset-free disturbances, as one stage.

    Parameters
    ----------
    model : object
        The controller's prediction model (``rollout(x0, U, dt, substeps)``), 12 or 13
        states.
    dt_s : float
        The control period.
    substeps : int
        RK4 sub-steps of the prediction (the controller's rollout setting).
    air_data_gain : float
        Blending gain of vt, alpha, beta in gusts (1: as given).
    checks : bool
        Whether implausible states are replaced by the prediction.
    offset_free : bool
        Whether it estimates the disturbances.
    disturbance_tau_s : float
        Their observer's time constant in calm air.
    """

    def __init__(self, model, dt_s, substeps, air_data_gain=1.0, checks=True,
                 offset_free=False, disturbance_tau_s=5.0):
        #: the offset-free disturbance estimate (None: the paper's prediction model)
        self.disturbance = (DisturbanceObserver(dt_s, disturbance_tau_s)
                            if offset_free else None)
        #: the checks and the air-data blend
        self.checks = StateEstimator(model, dt_s, substeps, air_data_gain=air_data_gain,
                                     checks=checks, disturbance=self.disturbance)

    @classmethod
    def for_settings(cls, model, settings) -> EstimateGuard:
        """The guard a controller with these settings needs (``MPCSettings``: ``dt_s``,
        ``substeps``, ``air_data_gain``, ``sensor_checks``, ``offset_free``,
        ``disturbance_tau_s``).

        Parameters
        ----------
        model : object
            The controller's prediction model, as it predicts (an engine-lag model
            included).
        settings : object

        Returns
        -------
        EstimateGuard
        """
        s = settings
        return cls(model, s.dt_s, s.substeps, air_data_gain=s.air_data_gain,
                   checks=s.sensor_checks, offset_free=s.offset_free,
                   disturbance_tau_s=s.disturbance_tau_s)

    @property
    def offset_free(self) -> bool:
        """Whether it estimates the disturbances."""
        return self.disturbance is not None

    def reset(self) -> None:
        """Forget the last estimate and the disturbances (a new flight)."""
        self.checks.reset()

    def use_model(self, model) -> None:
        """Predict with this model from now on (the controller's changed: an engine
        failure announced)."""
        self.checks.model = model

    def relearn(self) -> bool:
        """Forget the disturbances (an announced fault changed the model or an input);
        whether there were any to forget.

        Between a fault and its announcement the disturbances absorb what the fault
        does (a jammed rudder's yaw, a stopped engine's drag); once the controller
        plans with the fault they would count it twice.  Measured on
        missions/faults/rudder-jam.yaml: kept, the heading change settled within 2 deg
        8.5 s later than without the disturbances; forgotten, as without them.
        """
        if self.disturbance is None:
            return False
        self.disturbance.reset()
        return True

    def check(self, x, u_applied) -> CheckedEstimate:
        """This step's estimate, checked against the model's prediction.

        Parameters
        ----------
        x : (12,) array
            The estimate (may hold NaN).
        u_applied : (4,) array
            The control held over the last period.

        Returns
        -------
        autopilot.core.contracts.CheckedEstimate
        """
        x = np.asarray(x, dtype=float)
        flags = {}
        if self.checks.active and np.all(np.isfinite(u_applied)):
            x = self.checks.update(x, u_applied)
            flags = self.checks.flags
        d = None if self.disturbance is None else self.disturbance.d.copy()
        return CheckedEstimate(x=x, flags=flags, disturbance=d, gusts=self.checks.gusts)

    def planned(self, diag: StepDiagnostics) -> None:
        """What the controller's step reports back: the model's state it planned from
        (the next prediction's start), the derivative offset it predicted with and its
        linearization's gamma; a step without a plan (``x_planned`` None) leaves no
        prediction, and the next estimate is taken as it is."""
        if diag.x_planned is None:
            self.checks.forget()
            return
        if diag.xdot_bias is not None:
            self.checks.bias = diag.xdot_bias
        self.checks.accept(diag.x_planned)
        if diag.gamma is not None:
            self.checks.gamma = diag.gamma

    def state(self):
        """What :meth:`check` depends on, for :meth:`restore` (a controller's prepare)."""
        return self.checks.state()

    def restore(self, saved) -> None:
        """Go back to a :meth:`state`."""
        self.checks.restore(saved)
