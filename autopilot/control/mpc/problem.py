"""What one INL-MPC control step's iterations share, and the cost a plan is judged by.

:meth:`autopilot.control.mpc.inlmpc.INLMPC._problem` builds a :class:`Problem` once per
control step from the target and the current state: the bounds in force (an
overshoot guard widened by the gusts measured, :func:`widen_guards`), the set point,
eq. 41's weights from the current state (:func:`eq41_weights`), the stage factors
of a terminal cost (:func:`terminal_factors`) and the QP instance.  Table 1's
iterations and the line search then read it; the line search compares plans by
:meth:`Problem.nl_cost`, the QP's cost on the nonlinear rollout.
"""

import dataclasses

import numpy as np

from autopilot.control.mpc.pathcost import RouteCost
from autopilot.core.states import NX, VT

#: an overshoot guard's bound is widened by this many times its state's gusts
#: (``StateEstimator.gusts``) above GUST_FLOOR: in turbulence a 0.2 m/s band cannot be
#: held (measured: with it unwidened, missions/envelope/gusty-changes.yaml's speed-up
#: settled 53.5 s late; its gusts there 0.68 m/s median)
GUARD_GUSTS = 3.0
#: the gusts below which the innovations are the model's own mismatch, not the air's
#: (airspeed: measured at most 0.028 m/s in calm air, missions/first-mission.yaml)
GUST_FLOOR = np.zeros(NX)
GUST_FLOOR[VT] = 0.05


@dataclasses.dataclass
class Problem:
    """What one control step's iterations share (SI, radians; padded to the model's
    states): the bounds in force, the set point, eq. 41's weights, the QP instance."""

    x0: np.ndarray
    u0: np.ndarray
    u_min: np.ndarray
    u_max: np.ndarray
    ud_min: np.ndarray
    ud_max: np.ndarray
    x_min: np.ndarray
    x_max: np.ndarray
    x_sp: np.ndarray
    x_typ: np.ndarray
    iq: np.ndarray          # the weighted states
    qt: np.ndarray          # their eq. 41 weights
    qt_full: np.ndarray     # the same over every state (0 elsewhere)
    rt: np.ndarray          # eq. 32's R / dT
    ib: np.ndarray          # the bounded states
    w_stage: np.ndarray | None
    w_nl: np.ndarray
    u_range: np.ndarray     # the convergence norm's unit per input
    qp: object
    dt: float
    route: RouteCost | None = None   # a route leg's path cost and the wind it predicts in

    def nl_cost(self, X, U_plan, slack_weight: float, slack_linear_weight: float) -> float:
        """The QP's cost evaluated on a nonlinear rollout X of plan U_plan (for the line
        search), with the slack penalty's weights."""
        e = X[1:, self.iq] - self.x_sp[self.iq]
        du = np.diff(np.vstack([self.u0, U_plan]), axis=0)
        J = float(np.sum(e * e * self.qt * self.w_nl) + np.sum(du * du * self.rt))
        if len(self.ib):
            ib = self.ib
            viol = np.maximum(X[1:, ib] - self.x_max[ib],
                              self.x_min[ib] - X[1:, ib]) / self.x_typ[ib]
            sb = np.maximum(viol.max(axis=0), 0.0)
            J += float(np.sum(slack_weight * sb * sb + slack_linear_weight * sb))
        if self.route is not None:
            J += self.route.cost(X[1:])
        return J


def widen_guards(x_min, x_max, target, gusts) -> None:
    """Widen each overshoot guard of ``target`` by the gusts measured, in place.

    Parameters
    ----------
    x_min, x_max : (nx,) arrays
        The state bounds in force; the bound on the far side of each guarded
        state's set point is moved out by ``GUARD_GUSTS`` times its gusts above
        ``GUST_FLOOR``.
    target : autopilot.control.mpc.Target
        Its ``guard`` (the guarded states) and ``x_sp``.
    gusts : (nx,) array
        ``StateEstimator.gusts``.
    """
    for i in target.guard:
        widen = GUARD_GUSTS * max(0.0, float(gusts[i]) - GUST_FLOOR[i])
        far = "max" if x_max[i] - target.x_sp[i] < target.x_sp[i] - x_min[i] else "min"
        if far == "max":
            x_max[i] += widen
        else:
            x_min[i] -= widen


def eq41_weights(q_w, x0, x_sp, x_typ, dt_s: float, nx: int):
    """Eq. 41's weights, fixed for the whole step from the current state x^0.

    Parameters
    ----------
    q_w : (nx,) array
        The target's Q weights (0: unweighted).
    x0, x_sp, x_typ : (nx,) arrays
        The current state, the set point and the typical deviations.
    dt_s : float
        The control period.
    nx : int
        The model's states.

    Returns
    -------
    iq : int array
        The weighted states.
    qt : array
        Their weights, q dT / max(|x^0 - x_sp|, x_typ)^2.
    qt_full : (nx,) array
        The same over every state (0 elsewhere).
    """
    iq = np.flatnonzero(q_w > 0)
    qt = q_w[iq] * dt_s / np.maximum(np.abs(x0[iq] - x_sp[iq]), x_typ[iq]) ** 2
    qt_full = np.zeros(nx)
    qt_full[iq] = qt
    return iq, qt, qt_full


def terminal_factors(s) -> np.ndarray | None:
    """The stage factors on the state weights of a terminal cost, or None.

    Parameters
    ----------
    s : autopilot.control.mpc.settings.MPCSettings
        Its ``terminal_weight`` on the last ``terminal_stages`` of ``hp``.

    Returns
    -------
    (hp,) array or None
        None for the paper's equal stages (``terminal_weight`` 1).
    """
    if s.terminal_weight == 1.0:
        return None
    w_stage = np.ones(s.hp)
    w_stage[s.hp - min(s.terminal_stages, s.hp):] = s.terminal_weight
    return w_stage
