"""Offset-free tracking: constant disturbances in the prediction model, estimated online.

The controller's model is x' = f(x, u).  The offset-free controller predicts with

    x' = f(x, u) + Bd d + Bw w

where ``d`` (:data:`DISTURBED`, one per row) are constant unknown offsets of the
derivatives of vt, alpha, beta, p, q, r and h, and ``w`` the estimated horizontal wind
on the position rows (a measured disturbance: the ground track drifts with it).  The
six dynamic rows take every steady force and moment the model gets wrong (a payload,
a CG, a thrust error: a constant specific force along x, y, z and moments L, M, N,
expressed at the flight condition as offsets of vt', alpha', beta', p', q', r'); the h
row takes a steady vertical wind, or a mean error of the estimated one.  The
kinematic rows (phi, theta, psi, xN, yE) are exact and get none.

The estimate: every control period the controller predicts the state one period
ahead from the state it used and the control it applied (its own model, the
disturbances included; :class:`autopilot.estimation.checks.StateEstimator`), and the
innovation e = x_measured - x_predicted of the disturbed rows is what the current
``d`` failed to explain.  Over one period a change Delta d moves those rows by
Gamma Delta d, Gamma = Gt Bd with Gt = int_0^dT expm(A s) ds from the controller's
last linearization; the observer takes a fraction of the step that explains the
innovation,

    d+ = d + lambda Delta d*,   lambda = 1 - exp(-dT / tau),

Delta d* the weighted least-squares fit of e = Gamma Delta d over the predicted rows;
an integrator with time constant ``disturbance_tau_s`` in calm air, stretched in
turbulence (:meth:`DisturbanceObserver.time_constant_s`); the deadbeat observer would
take lambda = 1 and pass the noise of every period into the plan.

This is the disturbance model and estimator of Pannocchia & Rawlings (AIChE J. 49,
2003) and Maeder, Borrelli & Morari (Automatica 45, 2009) on a nonlinear model: the
target calculation and the prediction both use d.  INL-MPC weights only the outputs
and the input moves, so its target is implicit: the QP finds the inputs that hold the
outputs at the set point in the prediction with d.  Detectability of the augmented
model (x, d) at a trim: rank [[I - A, -Bd], [C, Dd]] = n + nd (:func:`detectability`),
C = I since the controller is given all 12 states (docs/offset-free.md).
"""

from __future__ import annotations

import math

import numpy as np

from autopilot.core.states import ALPHA, BETA, NX, VT, XN, YE, H, P, Q, R
from autopilot.model.rollout import rk4_rollout

#: the derivative rows that carry a disturbance, in the order of ``d``
DISTURBED = (VT, ALPHA, BETA, P, Q, R, H)
#: the log's names of ``d``, with their units (deg for the angular rows)
DISTURBANCE_COLUMNS = ("dist_vt_mps2", "dist_alpha_dps", "dist_beta_dps", "dist_p_dps2",
                       "dist_q_dps2", "dist_r_dps2", "dist_h_mps")
#: SI -> the log's units, per entry of ``d``
_TO_USER = np.array([1.0, *(math.degrees(1.0),) * 5, 1.0])
#: the largest disturbance believed, per row (SI): several times what the loading range
#: and a 10 m/s steady wind need (+235 kg, the CG at either limit: measured
#: |vt'| <= 0.3 m/s^2, |alpha'| <= 1.5 deg/s, |q'| <= 2 deg/s^2), so a clipped
#: disturbance is a model the aircraft no longer resembles, not a loading
D_MAX = np.array([3.0, math.radians(10.0), math.radians(10.0), 2.0, 2.0, 2.0, 5.0])
#: the rows the wind acts on (north, east)
WIND_ROWS = (XN, YE)
ND = len(DISTURBED)
#: the rows whose one-period innovation the disturbances are fitted to: every state
#: but the horizontal position (its error is the wind estimate's, not the model's)
FITTED = tuple(i for i in range(NX) if i not in WIND_ROWS)
#: the least innovation noise a row is credited with (state units: 0.002 m/s, 0.002
#: deg, 0.01 deg/s, 0.01 m): the model's own mismatch over a period, measured with
#: ideal sensors in calm air, so no row dominates the fit for being noise-free
SIGMA_FLOOR_ALL = np.array([0.002] + [math.radians(0.002)] * 5 + [math.radians(0.01)] * 3
                           + [0.01, 0.01, 0.01])
SIGMA_FLOOR = SIGMA_FLOOR_ALL[list(FITTED)]
#: airspeed gusts (m/s RMS, ``StateEstimator.gusts``) up to which the observer keeps its
#: calm-air time constant: above the innovations of the model's own mismatch and of
#: realistic sensors in calm air (measured 0.03 m/s), below severity-1 turbulence's
#: (0.14-0.16 m/s)
GUST_REF_MPS = 0.05
#: the longest the observer's time constant is stretched to in turbulence, s
TAU_MAX_S = 300.0


def disturbance_matrix(nx: int = NX, rows=DISTURBED) -> np.ndarray:
    """Bd: the unit columns of the disturbed rows, (nx, nd).

    Parameters
    ----------
    nx : int
        The model's states (12, or 13 with the engine-lag state).
    rows : sequence of int
        The derivative rows with a disturbance.

    Returns
    -------
    numpy.ndarray
    """
    Bd = np.zeros((nx, len(rows)))
    for j, i in enumerate(rows):
        Bd[i, j] = 1.0
    return Bd


def xdot_bias(d, wind_ne_mps, nx: int = NX) -> np.ndarray:
    """The constant added to the model's derivative: Bd d + Bw w, (nx,).

    Parameters
    ----------
    d : (nd,) array
        The disturbances (:data:`DISTURBED` order, SI).
    wind_ne_mps : (2,) array
        The horizontal wind, north and east (the air moves toward it).
    nx : int

    Returns
    -------
    numpy.ndarray
    """
    c = np.zeros(nx)
    c[list(DISTURBED)] = d
    c[list(WIND_ROWS)] = wind_ne_mps
    return c


def biased_rollout(model, x0, U, dt, substeps, bias):
    """The model's rollout of plan U with ``bias`` added to its derivative.

    A model whose ``rollout`` takes ``xdot_bias`` (``takes_xdot_bias``: every
    compiled aircraft model) adds it in its own compiled loop; any other model is integrated
    here with RK4 on ``model.f`` plus the bias (same arithmetic, slower).

    Returns
    -------
    X : (hp+1, nx) array
    F : (hp, nx) array
        f(x^k, u^(k+1)) + bias.
    """
    if bias is None:
        return model.rollout(x0, U, dt, substeps)
    if getattr(model, "takes_xdot_bias", False):
        return model.rollout(x0, U, dt, substeps, xdot_bias=bias)
    bias = np.asarray(bias, dtype=float)
    F = np.empty((len(U), len(x0)))
    X = rk4_rollout(lambda x, u: np.asarray(model.f(x, u), dtype=float) + bias, x0, U,
                    dt, substeps, F)
    return X, F


def detectability_matrix(A_d, Bd_d, C, Dd) -> np.ndarray:
    """[[I - A, -Bd], [C, Dd]] of the augmented model x+ = A x + Bd d, y = C x + Dd d.

    Parameters
    ----------
    A_d : (n, n) array
        The discrete-time state matrix at the trim.
    Bd_d : (n, nd) array
        How the disturbances enter the state over one period (Gt Bd for a constant
        derivative offset).
    C : (ny, n) array
    Dd : (ny, nd) array
        How they enter the measurement (0 for input-type disturbances).

    Returns
    -------
    numpy.ndarray, shape (n + ny, n + nd)
    """
    A_d, Bd_d = np.atleast_2d(A_d), np.atleast_2d(Bd_d)
    n = A_d.shape[0]
    return np.block([[np.eye(n) - A_d, -Bd_d], [np.atleast_2d(C), np.atleast_2d(Dd)]])


def detectability(A_d, Bd_d, C, Dd, rtol: float = 1e-9) -> dict:
    """The rank condition of Pannocchia & Rawlings (2003), Lemma 1, numerically.

    The augmented model (x, d) with (A, C) detectable is detectable iff
    rank [[I - A, -Bd], [C, Dd]] = n + nd.

    Parameters
    ----------
    A_d, Bd_d, C, Dd : arrays
        As :func:`detectability_matrix`.
    rtol : float
        Singular values below ``rtol`` times the largest count as zero.

    Returns
    -------
    dict
        ``rank``, ``required`` (n + nd), ``detectable`` (bool) and
        ``sigma_min_rel`` (the smallest singular value over the largest).
    """
    M = detectability_matrix(A_d, Bd_d, C, Dd)
    s = np.linalg.svd(M, compute_uv=False)
    rank = int(np.sum(s > rtol * s[0]))
    required = M.shape[1]
    return {"rank": rank, "required": required, "detectable": rank == required,
            "sigma_min_rel": float(s[-1] / s[0])}


class DisturbanceObserver:
    """The disturbance estimate ``d`` of the offset-free controller (module docstring).

    Parameters
    ----------
    dt_s : float
        The control period.
    tau_s : float
        The observer's time constant (> 0).
    """

    def __init__(self, dt_s: float, tau_s: float):
        self.dt_s = float(dt_s)
        self.tau_s = float(tau_s)
        self.reset()

    def reset(self) -> None:
        """No disturbance known (a new flight, or a new model after a fault)."""
        self.d = np.zeros(ND)

    def time_constant_s(self, gust_vt_mps: float = 0.0) -> float:
        """The observer's time constant in gusts of this airspeed RMS (m/s).

        ``tau_s`` in calm air, stretched by the square of the gusts' ratio to
        ``GUST_REF_MPS`` above it (up to ``TAU_MAX_S``).  Turbulence is noise to the
        observer: a Kalman filter's gain for a random-walk disturbance falls as the
        noise's RMS, and gusts are coloured noise (Dryden: correlated over L/V ~ 10 s at
        1 km, MIL-F-8785C), a period's innovation worth a fraction of an independent
        one, which stretches it further.  Measured in severity-3 turbulence
        (missions/envelope/gusty-changes.yaml): with 5 s throughout, the largest
        altitude deviation 17-22 m against 11-14 m without the disturbances; stretched
        linearly (to 60 s), 12 m, but the speed-up's largest overshoot 4.1-4.4 m/s
        against 3.8-4.0; stretched as the square (to 300 s), 3.8-4.0 m/s and 12 m.
        """
        ratio = float(gust_vt_mps) / GUST_REF_MPS if math.isfinite(gust_vt_mps) else 0.0
        return min(TAU_MAX_S, self.tau_s * max(1.0, ratio * ratio))

    def update(self, innovation, gamma=None, sigma=None, gust_vt_mps: float = 0.0) -> bool:
        """Take a fraction of the step that best explains one period's innovation.

        The step is the weighted least-squares Delta d of e = Gamma Delta d over the
        rows the model predicts (all but xN and yE, whose errors are the wind's),
        each row weighted by 1 / sigma^2: an attitude row, smooth in the estimate,
        tells a moment better than the noisy rate row it integrates.

        Parameters
        ----------
        innovation : (12,) array
            Measured minus predicted state over the last period.
        gamma : (12, nd) array, optional
            (Gt Bd)[:12] at the last linearization (:func:`gamma_of`); None: dT on
            the disturbed rows (the first-order effect of a constant offset).
        sigma : (12,) array, optional
            The innovations' noise per row (state units); None: ``SIGMA_FLOOR``.
        gust_vt_mps : float
            The airspeed's gusts (:meth:`time_constant_s`).

        Returns
        -------
        bool
            Whether ``d`` changed (a non-finite innovation changes nothing).
        """
        e = np.asarray(innovation, dtype=float)[list(FITTED)]
        if not np.all(np.isfinite(e)):
            return False
        G = None if gamma is None else np.asarray(gamma, dtype=float)[list(FITTED)]
        if G is None or not np.all(np.isfinite(G)):
            G = disturbance_matrix(NX)[list(FITTED)] * self.dt_s
        sig = SIGMA_FLOOR if sigma is None else np.maximum(np.asarray(sigma)[list(FITTED)],
                                                            SIGMA_FLOOR)
        sig = np.where(np.isfinite(sig), sig, SIGMA_FLOOR)
        Gw, ew = G / sig[:, None], e / sig
        step, *_ = np.linalg.lstsq(Gw, ew, rcond=None)
        gain = 1.0 - math.exp(-self.dt_s / self.time_constant_s(gust_vt_mps))
        self.d = np.clip(self.d + gain * step, -D_MAX, D_MAX)
        return True

    def user_units(self) -> np.ndarray:
        """``d`` in the log's units (:data:`DISTURBANCE_COLUMNS`)."""
        return user_units(self.d)


def user_units(d) -> np.ndarray:
    """Disturbances (SI, :data:`DISTURBED` order) in the log's units (deg for angles)."""
    return np.asarray(d, dtype=float) * _TO_USER


def gamma_of(Gt0, nx: int) -> np.ndarray:
    """(Gt Bd)[:12]: how a constant change of ``d`` moves the 12 states in a period.

    Parameters
    ----------
    Gt0 : (nx, nx) array
        int_0^dT expm(A s) ds at the period's start (``discretize``'s Gt, stage 0).
    nx : int

    Returns
    -------
    (12, nd) array
    """
    return (np.asarray(Gt0) @ disturbance_matrix(nx))[:NX]


__all__ = ["DISTURBANCE_COLUMNS", "DISTURBED", "D_MAX", "DisturbanceObserver", "ND",
           "WIND_ROWS", "biased_rollout", "detectability", "detectability_matrix",
           "disturbance_matrix", "gamma_of", "user_units", "xdot_bias"]
