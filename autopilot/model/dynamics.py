"""Generic flat-earth 12-state rigid-body equations (Stevens & Lewis, SPEC eq. 4), compiled.

Independent of the aircraft: the aircraft supplies the body-axis force and the
moment about the CG, each as an affine function of alpha_dot,

    F = F0 + F1 * alpha_dot,   M = M0 + M1 * alpha_dot,

plus the engine's angular momentum h_eng along the body x axis.  Because the
alpha_dot terms (CLadot, Cmadot) make x_dot = f(x, u) implicit in alpha_dot, and
alpha_dot enters the u_b', w_b' rows (hence the alpha' row) linearly, the implicit
equation alpha' = a0 + a1 alpha' is solved in closed form: alpha' = a0 / (1 - a1).

Inertia coefficients c1..c9 follow Stevens & Lewis eq. 2.4-6 (with Jxz,
``autopilot.model.inertia``); the h_eng
terms follow S&L eq. 2.4-5 with the rotor spinning about body x:
p' += c4 q h_eng, q' -= c7 r h_eng, r' += c9 q h_eng.
"""

from __future__ import annotations

import math

from .jit import jit
from .layout import C1, C2, C3, C4, C5, C6, C7, C8, C9, MASS, G


@jit
def eom(x, fm, K, xd, acc):
    """State derivative of the 12-state flat-earth model.

    Parameters
    ----------
    x : float array, at least 12
        [vt, alpha, beta, phi, theta, psi, p, q, r, xN, yE, h] (SI, rad).
    fm : tuple of 13 float
        (Fx0, Fy0, Fz0, Fx1, Fy1, Fz1, L0, M0, N0, L1, M1, N1, h_eng): body forces (N)
        and moments about the CG (N m) at alpha_dot = 0 and their derivatives with
        respect to alpha_dot, and the engine angular momentum along body x (kg m^2/s).
    K : float array
        The model's constants (``autopilot.model.layout``): mass, g, c1..c9.
    xd : float array, at least 12
        Receives the state derivative in its first 12 entries.
    acc : float array, 7
        Receives (udot, vdot, wdot, pdot, qdot, rdot, alpha_dot): body accelerations
        (m/s^2), angular accelerations (rad/s^2) and the solved alpha_dot (rad/s).
    """
    vt, alpha, beta, phi, theta, psi, p, q, r = (x[0], x[1], x[2], x[3], x[4], x[5],
                                                  x[6], x[7], x[8])
    fx0, fy0, fz0, fx1, fy1, fz1, l0, m0, n0, l1, m1, n1, h_eng = fm
    g = K[G]
    ca, sa = math.cos(alpha), math.sin(alpha)
    cb, sb = math.cos(beta), math.sin(beta)
    cph, sph = math.cos(phi), math.sin(phi)
    cth, sth = math.cos(theta), math.sin(theta)
    cps, sps = math.cos(psi), math.sin(psi)
    ub = vt * ca * cb
    vb = vt * sb
    wb = vt * sa * cb
    inv_m = 1.0 / K[MASS]
    # translational accelerations at alpha_dot = 0, and their alpha_dot sensitivity
    ud0 = r * vb - q * wb - g * sth + fx0 * inv_m
    vd0 = -r * ub + p * wb + g * sph * cth + fy0 * inv_m
    wd0 = q * ub - p * vb + g * cph * cth + fz0 * inv_m
    ud1 = fx1 * inv_m
    vd1 = fy1 * inv_m
    wd1 = fz1 * inv_m
    den = ub * ub + wb * wb
    a0 = (ub * wd0 - wb * ud0) / den
    a1 = (ub * wd1 - wb * ud1) / den
    adot = a0 / (1.0 - a1)
    ud = ud0 + ud1 * adot
    vd = vd0 + vd1 * adot
    wd = wd0 + wd1 * adot
    lm = l0 + l1 * adot
    mm = m0 + m1 * adot
    nm = n0 + n1 * adot
    vtd = (ub * ud + vb * vd + wb * wd) / vt
    betad = (vd * vt - vb * vtd) / (vt * vt * cb)
    # kinematics (S-L eq. 1.4-4)
    qs_rc = q * sph + r * cph
    phid = p + (sth / cth) * qs_rc
    thetad = q * cph - r * sph
    psid = qs_rc / cth
    # moments (S-L eq. 2.4-5 with the rotor's h_eng along body x)
    c1, c2, c3, c4, c5 = K[C1], K[C2], K[C3], K[C4], K[C5]
    c6, c7, c8, c9 = K[C6], K[C7], K[C8], K[C9]
    pd = (c1 * r + c2 * p + c4 * h_eng) * q + c3 * lm + c4 * nm
    qd = (c5 * p - c7 * h_eng) * r - c6 * (p * p - r * r) + c7 * mm
    rd = (c8 * p - c2 * r + c9 * h_eng) * q + c4 * lm + c9 * nm
    # navigation: [xN', yE', -h'] = B^T [u, v, w] (S-L eq. 1.4-10)
    xnd = (ub * cth * cps + vb * (sph * sth * cps - cph * sps)
           + wb * (cph * sth * cps + sph * sps))
    yed = (ub * cth * sps + vb * (sph * sth * sps + cph * cps)
           + wb * (cph * sth * sps - sph * cps))
    hd = ub * sth - vb * sph * cth - wb * cph * cth
    xd[0], xd[1], xd[2], xd[3], xd[4], xd[5] = vtd, adot, betad, phid, thetad, psid
    xd[6], xd[7], xd[8], xd[9], xd[10], xd[11] = pd, qd, rd, xnd, yed, hd
    acc[0], acc[1], acc[2], acc[3], acc[4], acc[5], acc[6] = ud, vd, wd, pd, qd, rd, adot
