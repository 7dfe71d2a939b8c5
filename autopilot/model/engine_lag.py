"""A 13th state for the engine's response to throttle (optional model extension).

The paper's 12-state model makes thrust follow the throttle instantly; JSBSim's
c172p does not: its propeller spins up through the engine/propeller power balance,
and a throttle step reaches 63 % of its thrust change after ~1.5 s (REFERENCE,
Propulsion; re-measured here: t63 = 1.57 s for +0.2, 1.45 s for -0.2 at 45 m/s,
1000 m, a least-squares first-order fit tau = 1.2-1.3 s).  With a 0.5 s control
period the unmodelled lag shows as a lightly damped airspeed/throttle oscillation
after a level-off.

``EngineLagModel`` wraps a 12-state model and adds the *effective throttle*
``thtl_eff`` as state 13 with first-order dynamics

    thtl_eff' = (thtl_cmd - thtl_eff) / tau,

the thrust (and everything else the throttle drives: torque, propwash, h_eng)
being computed from ``thtl_eff``.  Stevens & Lewis carry an engine power-lag
state the same way in their F-16 model (13 states, "pow").  The controller does
not measure ``thtl_eff``: it knows the throttle it commanded, so it observes the
state by running the same first-order filter on its own commands (``observe``).
"""

import math

import numpy as np

NX_BASE = 12
THTL_EFF = 12  # index of the effective throttle in the augmented state


class EngineLagModel:
    """A 12-state model plus a first-order throttle-to-engine lag (13 states).

    Parameters
    ----------
    base : object
        The 12-state model (``C172Model``): ``f``, ``f_scalar``, ``jacobians``.
    tau_s : float
        Time constant of the lag, s (> 0).

    Notes
    -----
    The augmented Jacobians are assembled exactly from the base model's:
    ``A13 = [[A, B[:, 0]], [0, -1/tau]]`` and ``B13 = [[0, B[:, 1:]], [1/tau, 0]]``.
    """

    nx = NX_BASE + 1
    nu = 4

    def __init__(self, base, tau_s: float):
        if not tau_s > 0:
            raise ValueError(f"engine lag tau_s = {tau_s!r}: allowed a positive number")
        self.base = base
        self.tau_s = float(tau_s)

    def _split(self, x, u):
        x = np.asarray(x, dtype=float)
        u = np.asarray(u, dtype=float)
        u_eff = np.array(np.broadcast_to(u, x.shape[:-1] + (4,)), dtype=float)
        u_eff[..., 0] = x[..., THTL_EFF]
        return x[..., :NX_BASE], u_eff, u[..., 0] if u.ndim == x.ndim else u[0]

    def f(self, x, u):
        """State derivative of the 13-state model, on a point or a batch."""
        x12, u_eff, thtl_cmd = self._split(x, u)
        out = np.empty(np.shape(x))
        out[..., :NX_BASE] = self.base.f(x12, u_eff)
        out[..., THTL_EFF] = (thtl_cmd - np.asarray(x)[..., THTL_EFF]) / self.tau_s
        return out

    def f_scalar(self, x, u):
        """The fast single-point path on plain sequences (see ``C172Model.f_scalar``)."""
        d = self.base.f_scalar(x[:NX_BASE], [x[THTL_EFF], u[1], u[2], u[3]])
        d.append((u[0] - x[THTL_EFF]) / self.tau_s)
        return d

    def jacobians(self, X, U):
        """(A (N,13,13), B (N,13,4)) from the base model's Jacobians."""
        X12, U_eff, _ = self._split(np.atleast_2d(X), np.atleast_2d(U))
        A12, B12 = self.base.jacobians(X12, U_eff)
        n = len(X12)
        A = np.zeros((n, self.nx, self.nx))
        B = np.zeros((n, self.nx, 4))
        A[:, :NX_BASE, :NX_BASE] = A12
        A[:, :NX_BASE, THTL_EFF] = B12[:, :, 0]
        A[:, THTL_EFF, THTL_EFF] = -1.0 / self.tau_s
        B[:, :NX_BASE, 1:] = B12[:, :, 1:]
        B[:, THTL_EFF, 0] = 1.0 / self.tau_s
        return A, B

    def observe(self, x12, u_applied, dt_s, memory):
        """Augment a measured 12-state with the effective throttle.

        Parameters
        ----------
        x12 : (12,) array
            The measured state.
        u_applied : (4,) array
            The control held over the last ``dt_s`` (the one applied now).
        dt_s : float
            The control period.
        memory : float or None
            The previous call's effective throttle (None on the first step: the
            engine is taken as settled at ``u_applied``).

        Returns
        -------
        x13 : (13,) array
        memory : float
        """
        thtl = float(u_applied[0])
        if memory is None:
            eff = thtl
        else:  # exact solution of the lag over one period of constant command
            eff = thtl + (memory - thtl) * math.exp(-dt_s / self.tau_s)
        return np.append(np.asarray(x12, dtype=float), eff), eff
