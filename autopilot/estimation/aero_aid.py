"""The aerodynamic aid, compiled: the accelerometer as a sideslip and gust sensor.

An accelerometer at the CG measures the aerodynamic (and propulsive) force over the
mass.  Its lateral part is the side force and its normal part the lift, both known to
the controller's own model of the aircraft (``AircraftModel.body_forces_around``:
the aircraft's aero function trees and engines, compiled in its module,
:mod:`autopilot.model.drivers`).  At the start of every control period the model's
force is tabulated around the estimate (:func:`force_table`: the value and its
central-difference gradient in the body air velocity, the rates and the controls,
21 points, 0.025 ms), and every
``P_AID_INTERVAL_S`` within the period the means of the lateral and normal specific
force are fused against that table's::

    f_y = F_y(u, v, w, p, q, r, controls) / m + b_ay
    f_z = F_z(u, v, w, p, q, r, controls) / m + b_az + b_lift

at the estimate's air velocity (ground velocity less the wind, in body axes), the
gyro's mean rates and the applied controls (m: the model's mass).  Over a period of
0.5 s the table's linearity costs nothing measurable: the estimate moves by tenths of
a degree of sideslip, where the side force is linear.  On the c172p the model's
lateral specific force matches JSBSim's to about 1e-5 m/s^2 and the normal one to
0.01 m/s^2 in calm air, 0.07 in turbulence, where the alpha-dot term it leaves out
shows.

* The lateral force makes beta, and with it the crosswind, observable in straight
  flight (without it sideslip and crosswind cannot be told apart); it updates the
  whole state.
* The normal force sees vertical gusts (alpha changes the lift by ~2 m/s^2 per
  degree at 45 m/s).  It updates only the vertical wind and the lift bias (a
  Schmidt, or consider, update: the other states' uncertainty enters the gain,
  but they are not corrected).  Letting it correct the attitude too made the
  tilt, the accelerometer's x bias and a mass scale drift together along a
  direction straight flight cannot see (measured: 1 deg of alpha in 100 s), so the
  angle of attack stays kinematic (attitude less flight path) at low frequency,
  the vertical gust (a zero-mean Gauss-Markov state) carries the fast part, and
  the lift bias takes what is left: a payload the model does not know (18 % more
  mass is 1.8 m/s^2 of lift bias).

The ``zero-beta`` variant (ArduPilot's and PX4's synthetic sideslip) fuses beta = 0
instead and needs no model.
"""

from __future__ import annotations

import math

import numpy as np

from autopilot.core.jit import jit
from autopilot.estimation.fusion import fuse, health, nis_only
from autopilot.estimation.ins import air_body, dcm, inject
from autopilot.estimation.layout import (
    A_GUST,
    A_N,
    A_NIS,
    A_SUM_FY,
    A_SUM_FZ,
    A_SUM_P,
    A_SUM_Q,
    A_SUM_R,
    A_T,
    A_T_AID,
    AID_MODEL,
    AID_ZERO_BETA,
    E_ATT,
    E_BA,
    E_LIFT,
    E_VEL,
    E_WIND,
    N_ERR,
    P_AID,
    P_AID_INTERVAL_S,
    P_GATE2,
    P_GUST_MAX,
    P_GUST_MIN,
    P_GUST_RATE,
    P_MASS,
    P_NIS_TAU_S,
    P_R_BETA,
    P_R_FY,
    P_R_FZ,
    S_AERO,
    XS_BA,
    XS_BG,
    XS_LIFT,
)

#: central-difference step of the forces' Jacobian in the air velocity, m/s
STEP_MPS = 0.01
#: below this airspeed the aid is not used, m/s
MIN_VT_MPS = 5.0


#: the force table's inputs: body air velocity (3), rates (3), controls (4)
N_TABLE_IN = 10
#: the table: inputs at its point (10), (F_y, F_z) there (2), their gradients (2 x 10)
N_TABLE = N_TABLE_IN + 2 + 2 * N_TABLE_IN
#: central-difference steps of the table: m/s, rad/s, throttle and deg
TABLE_STEPS = (0.5, 0.5, 0.5, 0.01, 0.01, 0.01, 0.01, 0.1, 0.1, 0.1)


def force_table(model, va_body, rates, h_m: float, u) -> np.ndarray:
    """The model's side and normal force around a point, for :func:`aero_force`.

    Parameters
    ----------
    model : object
        With ``body_forces_around(z0, steps, h_m) -> (21, 3)``
        (:class:`autopilot.model.AircraftModel`, compiled).
    va_body : (3,) array
        Air velocity in body axes, m/s.
    rates : (3,) array
        p, q, r, rad/s.
    h_m : float
    u : (4,) array
        [thtl, de_deg, da_deg, dr_deg], as the model takes them.

    Returns
    -------
    (N_TABLE,) array
        The point, the forces there (N) and their central-difference gradients.
    """
    z0 = np.concatenate([np.asarray(va_body, float), np.asarray(rates, float),
                         np.asarray(u, float)])
    steps = np.asarray(TABLE_STEPS)
    F = model.body_forces_around(z0, steps, h_m)[:, 1:3]
    grad = (F[1:1 + N_TABLE_IN] - F[1 + N_TABLE_IN:]) / (2.0 * steps[:, None])
    return np.concatenate([z0, F[0], grad[:, 0], grad[:, 1]])


@jit
def aero_force(xs, R, va, rates, u, FT, dv):
    """The model's side and normal force (N) at the estimate, air velocity + ``dv``,
    from the period's force table ``FT`` (:func:`force_table`).

    ``va`` gets the unperturbed air velocity in body axes; ``rates`` is (p, q, r).
    """
    dcm(xs, R)
    air_body(xs, R, va)
    fy, fz = FT[N_TABLE_IN], FT[N_TABLE_IN + 1]
    gy, gz = N_TABLE_IN + 2, 2 * N_TABLE_IN + 2
    for j in range(N_TABLE_IN):
        if j < 3:
            z = va[j] + dv[j]
        elif j < 6:
            z = rates[j - 3]
        else:
            z = u[j - 6]
        fy += FT[gy + j] * (z - FT[j])
        fz += FT[gz + j] * (z - FT[j])
    return fy, fz


@jit
def chain(R, d, an, ae, ad, H):
    """H (error-state row) of a function of the body air velocity with gradient d.

    v_air,body = R' (v - w): d/dv = R d, d/dw = -R d and, for the attitude error
    e (R = (I + [e]x) R^), d/de = (R d) x v_air,NED.
    """
    rd0 = R[0, 0] * d[0] + R[0, 1] * d[1] + R[0, 2] * d[2]
    rd1 = R[1, 0] * d[0] + R[1, 1] * d[1] + R[1, 2] * d[2]
    rd2 = R[2, 0] * d[0] + R[2, 1] * d[1] + R[2, 2] * d[2]
    for i in range(N_ERR):
        H[i] = 0.0
    H[E_VEL], H[E_VEL + 1], H[E_VEL + 2] = rd0, rd1, rd2
    H[E_WIND], H[E_WIND + 1], H[E_WIND + 2] = -rd0, -rd1, -rd2
    H[E_ATT] = rd1 * ad - rd2 * ae
    H[E_ATT + 1] = rd2 * an - rd0 * ad
    H[E_ATT + 2] = rd0 * ae - rd1 * an


@jit
def fuse_aero(xs, P, hs, acc, u, prm, FT, R, va, H, H2, w, dv, d):
    """Fuse the interval's mean lateral and normal specific force (module docstring).

    The two share one linearization: the second innovation is moved by the first
    correction (H2 dx), which makes the pair one vector update with diagonal noise.
    ``d`` is scratch (6), ``H2`` a second row.
    """
    n = acc[A_N]
    if n <= 0.0:
        return
    fy, fz = acc[A_SUM_FY] / n, acc[A_SUM_FZ] / n
    rates = d[0:3]
    rates[0] = acc[A_SUM_P] / n - xs[XS_BG]
    rates[1] = acc[A_SUM_Q] / n - xs[XS_BG + 1]
    rates[2] = acc[A_SUM_R] / n - xs[XS_BG + 2]
    t = acc[A_T]
    acc[A_SUM_FY] = acc[A_SUM_FZ] = acc[A_SUM_P] = acc[A_SUM_Q] = acc[A_SUM_R] = 0.0
    acc[A_N] = 0.0
    acc[A_T_AID] = t
    dcm(xs, R)
    an, ae, ad = air_body(xs, R, va)
    vt = math.sqrt(va[0] * va[0] + va[1] * va[1] + va[2] * va[2])
    if not (math.isfinite(fy) and math.isfinite(fz)) or vt < MIN_VT_MPS:
        return
    if prm[P_AID] == AID_ZERO_BETA:
        vb = va[1]
        cb = math.sqrt(max(1e-9, 1.0 - (vb / vt) ** 2))
        d[3] = -vb * va[0] / vt ** 3 / cb
        d[4] = (1.0 / vt - vb * vb / vt ** 3) / cb
        d[5] = -vb * va[2] / vt ** 3 / cb
        chain(R, d[3:6], an, ae, ad, H)
        y = -math.asin(max(-1.0, min(1.0, vb / vt)))
        if nis_only(P, H, y, prm[P_R_BETA]) <= prm[P_GATE2]:
            fuse(xs, P, H, y, prm[P_R_BETA], 0.0, w)
        return
    if prm[P_AID] != AID_MODEL:
        return
    mass = prm[P_MASS]
    dv[:] = 0.0
    fy0, fz0 = aero_force(xs, R, va, rates, u, FT, dv)
    gy = d[3:6]
    for k in range(3):           # gradients of the lateral (gy) and normal (H2) force
        dv[:] = 0.0
        dv[k] = STEP_MPS
        y_hi, z_hi = aero_force(xs, R, va, rates, u, FT, dv)
        dv[k] = -STEP_MPS
        y_lo, z_lo = aero_force(xs, R, va, rates, u, FT, dv)
        gy[k] = (y_hi - y_lo) / (2.0 * STEP_MPS * mass)
        H2[k] = (z_hi - z_lo) / (2.0 * STEP_MPS * mass)
    for k in range(3):
        dv[k] = H2[k]
    chain(R, dv, an, ae, ad, H2)
    chain(R, gy, an, ae, ad, H)
    H[E_BA + 1] = 1.0
    H2[E_BA + 2] = 1.0
    H2[E_LIFT] = 1.0
    y1 = fy - (fy0 / mass + xs[XS_BA + 1])
    y2 = fz - (fz0 / mass + xs[XS_BA + 2] + xs[XS_LIFT])
    nis_z = nis_only(P, H2, y2, prm[P_R_FZ])
    nis = max(nis_only(P, H, y1, prm[P_R_FY]), nis_z)
    adapt_gust(acc, nis_z, prm)
    if not health(hs, S_AERO, t, fy + fz, False, nis, prm):
        return
    fuse(xs, P, H, y1, prm[P_R_FY], 0.0, w)
    for i in range(N_ERR):
        y2 -= H2[i] * w[1, i]
    fuse_consider(xs, P, H2, y2, prm[P_R_FZ], E_WIND + 2, E_LIFT, w)


@jit
def adapt_gust(acc, nis, prm):
    """Set the gust level from the normal force's innovations (covariance matching).

    The normalized innovation squared averages 1 when the filter's gust level is
    right: its running mean (time constant ``P_NIS_TAU_S``) above 1 raises the
    level, below 1 lowers it, log-linearly at ``P_GUST_RATE`` per second, between
    ``P_GUST_MIN`` (calm air: the angle of attack stays kinematic and the lift bias
    is learnt) and ``P_GUST_MAX``.
    """
    dt = prm[P_AID_INTERVAL_S]
    a = min(1.0, dt / prm[P_NIS_TAU_S])
    acc[A_NIS] += a * (min(nis, 100.0) - acc[A_NIS])
    g = acc[A_GUST] * math.exp(prm[P_GUST_RATE] * dt * (acc[A_NIS] - 1.0))
    acc[A_GUST] = min(prm[P_GUST_MAX], max(prm[P_GUST_MIN], g))


@jit
def fuse_consider(xs, P, H, y, r, k1, k2, w):
    """A scalar update that corrects only the error states k1 and k2 (Schmidt).

    K = P H' / S on those two rows, 0 elsewhere; the covariance takes the Joseph
    form P - K H P - P H' K' + K S K' (exact for any gain), so the states left
    alone keep a consistent covariance.  ``w`` is scratch (2 x N_ERR).
    """
    s = r
    for i in range(N_ERR):
        acc = 0.0
        for j in range(N_ERR):
            if H[j] != 0.0:
                acc += P[i, j] * H[j]
        w[0, i] = acc
        s += H[i] * acc
    for i in range(N_ERR):
        w[1, i] = 0.0
    w[1, k1] = w[0, k1] / s
    w[1, k2] = w[0, k2] / s
    for i in range(N_ERR):          # P -= K (PH')' + (PH') K' - K S K'
        for j in range(N_ERR):
            P[i, j] += (-w[1, i] * w[0, j] - w[0, i] * w[1, j]
                        + w[1, i] * s * w[1, j])
    for i in range(N_ERR):
        w[1, i] *= y
    inject(xs, w[1])
