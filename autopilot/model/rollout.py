"""The generic rollout: RK4 on a model's ``f`` under a piecewise-constant plan.

What the controller predicts with, and what the estimate's guard checks a
measurement against, for a model without its own compiled ``rollout``
(:mod:`autopilot.estimation.disturbance`, :mod:`autopilot.control.mpc.inlmpc`).
"""

import numpy as np


def rk4_rollout(f, x0, U, dt, substeps, F_out=None):
    """Integrate ``x' = f(x, u)`` with RK4 under a piecewise-constant plan.

    The generic rollout for a model without its own compiled ``rollout``
    (``AircraftModel.rollout`` is the same arithmetic, compiled).

    Parameters
    ----------
    f : callable
        ``f(x, u) -> x_dot`` on a single point (1-D arrays); called
        ``4 * substeps * len(U)`` times, sequentially.
    x0 : (n,) array
        Initial state.
    U : (hp, m) array
        Plan; row k is held over interval k.
    dt : float
        Interval length, s.
    substeps : int
        RK4 steps per interval (h = dt / substeps).
    F_out : (hp, n) array, optional
        Filled with f(x^k, u^(k+1)), the first RK4 stage of each interval: the
        linearization's affine term needs exactly these (docs/design.md, Table 1 step 4).

    Returns
    -------
    X : (hp+1, n) array
        x^0 .. x^hp.
    """
    hp = len(U)
    X = np.empty((hp + 1, len(x0)))
    X[0] = x0
    h = dt / substeps
    x = np.asarray(x0, dtype=float)
    for k in range(hp):
        u = U[k]
        for j in range(substeps):
            k1 = np.asarray(f(x, u), dtype=float)
            if j == 0 and F_out is not None:
                F_out[k] = k1
            k2 = np.asarray(f(x + 0.5 * h * k1, u), dtype=float)
            k3 = np.asarray(f(x + 0.5 * h * k2, u), dtype=float)
            k4 = np.asarray(f(x + h * k3, u), dtype=float)
            x = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        X[k + 1] = x
    return X
