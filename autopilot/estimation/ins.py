"""The inertial part of the EKF, compiled: attitude algebra, INS prediction, covariance.

Strapdown navigation on a flat, non-rotating earth (the controller's model makes
the same approximation, ``autopilot.model.dynamics``; the earth's rate and Coriolis,
< 0.01 m/s^2 and 7.3e-5 rad/s here, end up in the bias estimates)::

    q+   = q (x) dq((gyro - b_g) dt)            body-frame rotation increment
    v+   = v + (R(q) (accel - b_a) + [0, 0, g]) dt
    p+   = p + (v + v+) / 2 dt

and the error-state covariance ``P+ = F P F' + Q`` with ``F = I + G``::

    G[pos, vel] = I dt,   G[vel, att] = -[R f]x dt,   G[vel, b_a] = -R dt,
    G[att, b_g] = -R dt

(the attitude error is a small rotation about NED axes; Sola, "Quaternion
kinematics for the error-state Kalman filter", 2017, section 7, global error).
G has non-zero rows only for the first 9 error states, so ``G P`` and ``G P G'``
are formed from sparse row products (:func:`g_times`), not dense 20x20 ones.  The
biases, the horizontal wind, the baro and lift biases are random walks; the
vertical wind is a Gauss-Markov gust (:func:`vertical_gust`).
"""

from __future__ import annotations

import math

import numpy as np

from autopilot.core.jit import jit
from autopilot.estimation.layout import (
    E_ATT,
    E_BA,
    E_BB,
    E_BG,
    E_LIFT,
    E_POS,
    E_VEL,
    E_WIND,
    N_ERR,
    P_GUST_TAU_S,
    P_Q_ACCEL,
    P_Q_BA,
    P_Q_BB,
    P_Q_BG,
    P_Q_GYRO,
    P_Q_LIFT,
    P_Q_WIND,
    XS_BA,
    XS_BB,
    XS_BG,
    XS_LIFT,
    XS_POS,
    XS_Q,
    XS_VEL,
    XS_WIND,
)


@jit
def dcm(xs, R):
    """Fill R (3x3) with the body-to-NED rotation of the quaternion in ``xs``."""
    w, x, y, z = xs[XS_Q], xs[XS_Q + 1], xs[XS_Q + 2], xs[XS_Q + 3]
    R[0, 0] = 1.0 - 2.0 * (y * y + z * z)
    R[0, 1] = 2.0 * (x * y - w * z)
    R[0, 2] = 2.0 * (x * z + w * y)
    R[1, 0] = 2.0 * (x * y + w * z)
    R[1, 1] = 1.0 - 2.0 * (x * x + z * z)
    R[1, 2] = 2.0 * (y * z - w * x)
    R[2, 0] = 2.0 * (x * z - w * y)
    R[2, 1] = 2.0 * (y * z + w * x)
    R[2, 2] = 1.0 - 2.0 * (x * x + y * y)


@jit
def rotate(xs, ax, ay, az, body):
    """Turn the attitude by the small rotation vector (ax, ay, az), rad.

    ``body``: about body axes (q (x) dq, the gyro's increment); else about NED axes
    (dq (x) q, an error-state correction).  The quaternion is renormalized.
    """
    ang = math.sqrt(ax * ax + ay * ay + az * az)
    if ang > 1e-12:
        s = math.sin(0.5 * ang) / ang
        dw, dx, dy, dz = math.cos(0.5 * ang), ax * s, ay * s, az * s
    else:
        dw, dx, dy, dz = 1.0, 0.5 * ax, 0.5 * ay, 0.5 * az
    w, x, y, z = xs[XS_Q], xs[XS_Q + 1], xs[XS_Q + 2], xs[XS_Q + 3]
    if body:
        nw = w * dw - x * dx - y * dy - z * dz
        nx = w * dx + x * dw + y * dz - z * dy
        ny = w * dy - x * dz + y * dw + z * dx
        nz = w * dz + x * dy - y * dx + z * dw
    else:
        nw = dw * w - dx * x - dy * y - dz * z
        nx = dw * x + dx * w + dy * z - dz * y
        ny = dw * y - dx * z + dy * w + dz * x
        nz = dw * z + dx * y - dy * x + dz * w
    n = math.sqrt(nw * nw + nx * nx + ny * ny + nz * nz)
    xs[XS_Q], xs[XS_Q + 1], xs[XS_Q + 2], xs[XS_Q + 3] = nw / n, nx / n, ny / n, nz / n


@jit
def set_euler(xs, phi, theta, psi):
    """Set the quaternion from Euler angles (z-y-x: psi, theta, phi), rad."""
    cr, sr = math.cos(0.5 * phi), math.sin(0.5 * phi)
    cp, sp = math.cos(0.5 * theta), math.sin(0.5 * theta)
    cy, sy = math.cos(0.5 * psi), math.sin(0.5 * psi)
    xs[XS_Q] = cr * cp * cy + sr * sp * sy
    xs[XS_Q + 1] = sr * cp * cy - cr * sp * sy
    xs[XS_Q + 2] = cr * sp * cy + sr * cp * sy
    xs[XS_Q + 3] = cr * cp * sy - sr * sp * cy


@jit
def euler(R):
    """(phi, theta, psi) of a body-to-NED rotation matrix; psi in (-pi, pi]."""
    s = -R[2, 0]
    s = 1.0 if s > 1.0 else (-1.0 if s < -1.0 else s)
    return math.atan2(R[2, 1], R[2, 2]), math.asin(s), math.atan2(R[1, 0], R[0, 0])


@jit
def predict_state(xs, gyro, accel, dt, g, R):
    """One strapdown step of the nominal state (module docstring); R gets R(q) before."""
    dcm(xs, R)
    fx = accel[0] - xs[XS_BA]
    fy = accel[1] - xs[XS_BA + 1]
    fz = accel[2] - xs[XS_BA + 2]
    for i in range(3):
        a = R[i, 0] * fx + R[i, 1] * fy + R[i, 2] * fz + (g if i == 2 else 0.0)
        v0 = xs[XS_VEL + i]
        xs[XS_VEL + i] = v0 + a * dt
        xs[XS_POS + i] += 0.5 * (v0 + xs[XS_VEL + i]) * dt
    rotate(xs, (gyro[0] - xs[XS_BG]) * dt, (gyro[1] - xs[XS_BG + 1]) * dt,
           (gyro[2] - xs[XS_BG + 2]) * dt, True)
    return fx, fy, fz


@jit
def g_times(y, S, R, dt, out):
    """out[0:9] = G y for an error-state vector y (the rows of G that are not zero).

    ``S`` is -[R f]x (without dt), ``R`` the body-to-NED rotation.
    """
    for i in range(3):
        out[E_POS + i] = dt * y[E_VEL + i]
        sv = 0.0
        sb = 0.0
        for j in range(3):
            sv += S[i, j] * y[E_ATT + j] - R[i, j] * y[E_BA + j]
            sb -= R[i, j] * y[E_BG + j]
        out[E_VEL + i] = dt * sv
        out[E_ATT + i] = dt * sb


@jit
def predict_cov(P, R, fb, dt, prm, hold_wind, gust, S, T, col, row):
    """P <- (I + G) P (I + G)' + Q for one IMU step (module docstring).

    ``fb`` is the bias-corrected specific force in body axes; ``S`` (3x3), ``T``
    (9 x N_ERR), ``col`` and ``row`` (N_ERR) are scratch.  ``hold_wind``: no process
    noise on the horizontal wind (dead reckoning on the wind estimate).  ``gust``:
    the gust level (m/s); the horizontal wind's random walk is at least the one a
    Gauss-Markov gust of that level and correlation time has (2 sigma^2 / tau).
    """
    for i in range(3):
        fn = R[i, 0] * fb[0] + R[i, 1] * fb[1] + R[i, 2] * fb[2]
        col[i] = fn
    # S = -[f_n]x
    S[0, 0] = 0.0
    S[0, 1] = col[2]
    S[0, 2] = -col[1]
    S[1, 0] = -col[2]
    S[1, 1] = 0.0
    S[1, 2] = col[0]
    S[2, 0] = col[1]
    S[2, 1] = -col[0]
    S[2, 2] = 0.0
    for c in range(N_ERR):        # T = G P, column by column (P is symmetric)
        for k in range(N_ERR):
            col[k] = P[k, c]
        g_times(col, S, R, dt, row)
        for a in range(9):
            T[a, c] = row[a]
    for a in range(9):            # P += G P + P G' + G P G'
        for k in range(N_ERR):
            col[k] = T[a, k]
        g_times(col, S, R, dt, row)
        for b in range(9):
            P[a, b] += row[b]
        for b in range(N_ERR):
            P[a, b] += T[a, b]
            P[b, a] += T[a, b]
    q_v = prm[P_Q_ACCEL] * dt * dt
    q_a = prm[P_Q_GYRO] * dt * dt
    for i in range(3):
        P[E_VEL + i, E_VEL + i] += q_v
        P[E_ATT + i, E_ATT + i] += q_a
        P[E_BG + i, E_BG + i] += prm[P_Q_BG] * dt
        P[E_BA + i, E_BA + i] += prm[P_Q_BA] * dt
    if not hold_wind:
        q_w = max(prm[P_Q_WIND], 2.0 * gust * gust / prm[P_GUST_TAU_S])
        for i in range(2):
            P[E_WIND + i, E_WIND + i] += q_w * dt
    P[E_BB, E_BB] += prm[P_Q_BB] * dt
    P[E_LIFT, E_LIFT] += prm[P_Q_LIFT] * dt


@jit
def vertical_gust(xs, P, dt, prm, sigma):
    """The vertical wind's Gauss-Markov step: w+ = a w, a = exp(-dt / tau), with
    process noise sigma^2 (1 - a^2), so its variance tends to sigma^2 and its mean
    to 0 (gusts; a steady vertical wind is not modelled).  ``sigma`` is the gust
    level the aerodynamic aid has set (``autopilot.estimation.aero_aid``)."""
    a = math.exp(-dt / prm[P_GUST_TAU_S])
    k = E_WIND + 2
    xs[XS_WIND + 2] *= a
    for i in range(N_ERR):
        P[k, i] *= a
        P[i, k] *= a
    P[k, k] += sigma * sigma * (1.0 - a * a)


@jit
def inject(xs, dx):
    """Add the error-state correction ``dx`` to the nominal state."""
    for i in range(3):
        xs[XS_POS + i] += dx[E_POS + i]
        xs[XS_VEL + i] += dx[E_VEL + i]
        xs[XS_BG + i] += dx[E_BG + i]
        xs[XS_BA + i] += dx[E_BA + i]
    for i in range(3):
        xs[XS_WIND + i] += dx[E_WIND + i]
    xs[XS_BB] += dx[E_BB]
    xs[XS_LIFT] += dx[E_LIFT]
    rotate(xs, dx[E_ATT], dx[E_ATT + 1], dx[E_ATT + 2], False)


@jit
def air_body(xs, R, out):
    """The air-relative velocity in body axes into ``out``; returns the NED one too."""
    an = xs[XS_VEL] - xs[XS_WIND]
    ae = xs[XS_VEL + 1] - xs[XS_WIND + 1]
    ad = xs[XS_VEL + 2] - xs[XS_WIND + 2]
    for i in range(3):
        out[i] = R[0, i] * an + R[1, i] * ae + R[2, i] * ad
    return an, ae, ad


def new_scratch():
    """The scratch arrays :func:`predict_cov` needs (S, T, col, row), allocated once."""
    return (np.zeros((3, 3)), np.zeros((9, N_ERR)), np.zeros(N_ERR), np.zeros(N_ERR))
