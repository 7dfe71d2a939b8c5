"""The compiled entry points of the model: a point, a batch, a rollout, Jacobians.

Every function evaluates the same physics (``forces.forces_moments`` and
``dynamics.eom`` at the density of ``atmosphere``), so a single point, a batch, the
controller's rollout and its Jacobians agree to the last bit wherever they meet the
same (x, u).  The state has 12 entries, or 13 with the engine-lag state
(``tau_s > 0``, ``autopilot.model.engine_lag``): then x[12] is the effective throttle
that drives the engine and x[12]' = (u[0] - x[12]) / tau_s.

``K, I`` are the model's packed constants (``autopilot.model.layout``).
"""

from __future__ import annotations

import numpy as np

from .atmosphere import atmosphere
from .dynamics import eom
from .forces import forces_moments, propulsion
from .jit import jit
from .layout import MASS

#: index of the effective throttle in the 13-state model
THTL_EFF = 12
#: number of body accelerations ``derivative`` reports (see ``dynamics.eom``)
N_ACC = 7


@jit
def derivative(x, u, tau_s, K, I, xd, acc):
    """x_dot of one point into ``xd`` (and the body accelerations into ``acc``)."""
    thtl = x[THTL_EFF] if tau_s > 0.0 else u[0]
    rho = atmosphere(x[11])[0]
    fm = forces_moments(K, I, x, thtl, u[1], u[2], u[3], rho)
    # the hand-written c172p's rotor spins about body x; its mass, g and c1..c9 sit at
    # layout.MASS on in dynamics.BODY_FIELDS' order
    eom(x, fm[:12] + (fm[12], 0.0, 0.0), K, MASS, xd, acc)
    if tau_s > 0.0:
        xd[THTL_EFF] = (u[0] - x[THTL_EFF]) / tau_s


@jit
def f_point(x, u, tau_s, K, I):
    """x_dot at one point (a new array)."""
    xd = np.empty(x.shape[0])
    acc = np.empty(N_ACC)
    derivative(x, u, tau_s, K, I, xd, acc)
    return xd


@jit
def f_batch(X, U, tau_s, K, I):
    """x_dot at every row of X under the matching row of U -> (N, nx)."""
    n, nx = X.shape
    F = np.empty((n, nx))
    acc = np.empty(N_ACC)
    for k in range(n):
        derivative(X[k], U[k], tau_s, K, I, F[k], acc)
    return F


@jit
def accelerations_batch(X, U, K, I):
    """Body accelerations (udot, vdot, wdot, pdot, qdot, rdot, alpha_dot) per row."""
    n = X.shape[0]
    out = np.empty((n, N_ACC))
    xd = np.empty(X.shape[1])
    for k in range(n):
        derivative(X[k], U[k], 0.0, K, I, xd, out[k])
    return out


@jit
def propulsion_batch(X, U, K, I):
    """(omega rad/s, thrust N, power W, induced velocity m/s) per row."""
    n = X.shape[0]
    out = np.empty((n, 4))
    for k in range(n):
        x = X[k]
        ub = x[0] * np.cos(x[1]) * np.cos(x[2])
        rho = atmosphere(x[11])[0]
        omega, thrust, power, v_ind = propulsion(K, I, U[k, 0], ub, x[11], rho)
        out[k, 0], out[k, 1], out[k, 2], out[k, 3] = omega, thrust, power, v_ind
    return out


@jit
def rollout(x0, U, dt, substeps, tau_s, K, I, bias):
    """RK4 under a piecewise-constant plan: X (hp+1, nx) and F = f(x^k, u^(k+1)) (hp, nx).

    ``substeps`` RK4 steps of dt / substeps per interval; F holds the first RK4 stage
    of each interval, which the linearization's affine term needs (SPEC sec. 2).
    ``bias``: a constant added to every derivative (length nx), or an empty array for
    none (the derivative exactly as ``derivative`` gives it).
    """
    hp = U.shape[0]
    nx = x0.shape[0]
    X = np.empty((hp + 1, nx))
    F = np.empty((hp, nx))
    X[0] = x0
    h = dt / substeps
    h2, h6 = 0.5 * h, h / 6.0
    x = x0.copy()
    xt = np.empty(nx)
    k1, k2, k3, k4 = np.empty(nx), np.empty(nx), np.empty(nx), np.empty(nx)
    acc = np.empty(N_ACC)
    nb = bias.shape[0]
    for k in range(hp):
        u = U[k]
        for j in range(substeps):
            derivative(x, u, tau_s, K, I, k1, acc)
            for i in range(nb):
                k1[i] += bias[i]
            if j == 0:
                F[k] = k1
            for i in range(nx):
                xt[i] = x[i] + h2 * k1[i]
            derivative(xt, u, tau_s, K, I, k2, acc)
            for i in range(nb):
                k2[i] += bias[i]
            for i in range(nx):
                xt[i] = x[i] + h2 * k2[i]
            derivative(xt, u, tau_s, K, I, k3, acc)
            for i in range(nb):
                k3[i] += bias[i]
            for i in range(nx):
                xt[i] = x[i] + h * k3[i]
            derivative(xt, u, tau_s, K, I, k4, acc)
            for i in range(nb):
                k4[i] += bias[i]
            for i in range(nx):
                x[i] = x[i] + h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        X[k + 1] = x
    return X, F


@jit
def jacobians(X, U, tau_s, fd_step, K, I):
    """A = df/dx (N, nx, nx), B = df/du (N, nx, 4) by central differences at each row.

    The 12-state part perturbs every component of z = [x^12, u] except xN and yE (on
    which f does not depend: their columns are exactly 0) by
    ``fd_step * max(1, |z_j|)``, dividing by the perturbation as rounded.  With the
    engine-lag state the 12-state Jacobians are taken at the effective throttle and
    assembled exactly: A13 = [[A, B[:, 0]], [0, -1/tau]], B13 = [[0, B[:, 1:]],
    [1/tau, 0]].
    """
    n, nx = X.shape
    A = np.zeros((n, nx, nx))
    Bm = np.zeros((n, nx, 4))
    z = np.empty(16)
    xp, xm = np.empty(12), np.empty(12)
    up, um = np.empty(4), np.empty(4)
    fp, fm = np.empty(12), np.empty(12)
    acc = np.empty(N_ACC)
    lag = tau_s > 0.0
    for k in range(n):
        for i in range(12):
            z[i] = X[k, i]
        z[12] = X[k, THTL_EFF] if lag else U[k, 0]
        for i in range(1, 4):
            z[12 + i] = U[k, i]
        for j in range(16):
            if j == 9 or j == 10:
                continue
            step = fd_step * max(1.0, abs(z[j]))
            for i in range(12):
                xp[i] = z[i]
                xm[i] = z[i]
            for i in range(4):
                up[i] = z[12 + i]
                um[i] = z[12 + i]
            if j < 12:
                xp[j] = z[j] + step
                xm[j] = z[j] - step
                h2 = xp[j] - xm[j]
            else:
                up[j - 12] = z[j] + step
                um[j - 12] = z[j] - step
                h2 = up[j - 12] - um[j - 12]
            derivative(xp, up, 0.0, K, I, fp, acc)
            derivative(xm, um, 0.0, K, I, fm, acc)
            for i in range(12):
                d = (fp[i] - fm[i]) / h2
                if j < 12:
                    A[k, i, j] = d
                elif j == 12 and lag:
                    A[k, i, THTL_EFF] = d
                else:
                    Bm[k, i, j - 12] = d
        if lag:
            A[k, THTL_EFF, THTL_EFF] = -1.0 / tau_s
            Bm[k, THTL_EFF, 0] = 1.0 / tau_s
    return A, Bm
