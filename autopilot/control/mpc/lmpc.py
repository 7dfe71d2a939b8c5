"""Classical linear MPC: the same QP, linearized once at a trim point (a baseline).

The paper's claim is that re-linearizing along the predicted trajectory beats MPC
on a model linearized at one equilibrium.  ``LinearMPC`` is that equilibrium MPC:
the same cost, weights, bounds and OSQP forms as ``INLMPC``, but the model is
replaced by its linearization at ``(x_trim, u_trim)``, discretized once, and the
QP is solved once per step (no iteration).
"""

import numpy as np

from autopilot.control.mpc.inlmpc import INLMPC
from autopilot.control.mpc.linearize import discretize, free_response
from autopilot.control.mpc.settings import MPCSettings
from autopilot.core.states import XN, YE


class LinearMPC(INLMPC):
    """MPC on the model linearized at one trim point, never re-linearized.

    Parameters
    ----------
    model : object
        The prediction model (only used once, for the linearization).
    x_trim, u_trim : arrays
        The linearization point, e.g. ``model.trim(vt_mps=45, h_m=1000)``.
    settings : MPCSettings, optional
        ``max_iter`` is forced to 1.
    """

    def __init__(self, model, x_trim, u_trim, settings: MPCSettings | None = None):
        settings = settings if settings is not None else MPCSettings()
        settings.max_iter = 1
        super().__init__(model, settings)
        self._uses_rollout = False  # the nonlinear model is used once, here, and never again
        model = self.model  # with the engine-lag state when settings ask for it
        u_trim = np.asarray(u_trim, dtype=float)
        x_trim = self._pad(x_trim, u_trim[0])  # a trimmed engine: thtl_eff = thtl
        A, B = model.jacobians(x_trim[None, :], u_trim[None, :])
        f0 = np.asarray(model.f(x_trim, u_trim), dtype=float)
        d = f0 - A[0] @ x_trim - B[0] @ u_trim
        At, Bt, Gt = discretize(A, B, self.s.dt_s)
        hp = self.s.hp
        self._At = np.repeat(At, hp, axis=0)
        self._Bt = np.repeat(Bt, hp, axis=0)
        self._Gt = np.repeat(Gt, hp, axis=0)
        self._D = np.repeat(d[None, :], hp, axis=0)
        self.x_trim, self.u_trim = x_trim, u_trim

    def _linearize(self, x0, XF, U, dt, wind_ne=None):
        # the offset-free disturbances are a constant derivative offset: the affine term
        D = self._D if self._bias is None else self._D + self._bias[None, :]
        if wind_ne is not None:   # a route leg predicts over the ground (the xN, yE rows)
            D = D.copy()
            D[:, XN] += wind_ne[0]
            D[:, YE] += wind_ne[1]
        self._gt0 = self._Gt[0]
        X_ref = free_response(self._At, self._Gt, D, x0, self._Bt, U)
        return self._At, self._Bt, X_ref
