"""Generic flat-earth 12-state rigid-body equations (Stevens & Lewis, the paper's eq. 4), compiled.

Independent of the aircraft: the aircraft supplies the body-axis force and the
moment about the CG, each as an affine function of alpha_dot,

    F = F0 + F1 * alpha_dot,   M = M0 + M1 * alpha_dot,

plus the engines' angular momentum h (a body-axis vector).  Because the
alpha_dot terms (CLadot, Cmadot) make x_dot = f(x, u) implicit in alpha_dot, and
alpha_dot enters the u_b', w_b' rows (hence the alpha' row) linearly, the implicit
equation alpha' = a0 + a1 alpha' is solved in closed form: alpha' = a0 / (1 - a1).

Inertia coefficients c1..c9 follow Stevens & Lewis eq. 2.4-6 (with Jxz,
``autopilot.model.inertia``); the rotors' angular momentum enters the moment
equations as S&L eq. 2.4-5's -omega x h (for a rotor along body x: p' += c4 q h,
q' -= c7 r h, r' += c9 q h).

The body constants are read from ``K`` at ``b + BODY_*`` (:data:`BODY_FIELDS`).
"""

from __future__ import annotations

import math

from autopilot.core.jit import jit

#: the body constants, in their order at ``K[b:]``: mass (kg), gravity (m/s^2),
#: Stevens & Lewis's c1..c9, and the alpha-dot and propwash switches (1 on, 0 off)
BODY_FIELDS = ("mass", "g", "c1", "c2", "c3", "c4", "c5", "c6", "c7", "c8", "c9",
               "k_adot", "k_wash")
(BODY_MASS, BODY_G, BODY_C1, BODY_C2, BODY_C3, BODY_C4, BODY_C5, BODY_C6, BODY_C7,
 BODY_C8, BODY_C9, BODY_K_ADOT, BODY_K_WASH) = range(len(BODY_FIELDS))
N_BODY = len(BODY_FIELDS)


@jit
def eom(x, fm, K, b, xd, acc):
    """State derivative of the 12-state flat-earth model.

    Parameters
    ----------
    x : float array, at least 12
        [vt, alpha, beta, phi, theta, psi, p, q, r, xN, yE, h] (SI, rad).
    fm : tuple of 15 float
        (Fx0, Fy0, Fz0, Fx1, Fy1, Fz1, L0, M0, N0, L1, M1, N1, hx, hy, hz): body forces
        (N) and moments about the CG (N m) at alpha_dot = 0 and their derivatives with
        respect to alpha_dot, and the rotors' angular momentum in body axes (kg m^2/s).
    K : float array
        Holds the body constants at ``b`` (:data:`BODY_FIELDS`).
    b : int
        Where they start.
    xd : float array, at least 12
        Receives the state derivative in its first 12 entries.
    acc : float array, 7
        Receives (udot, vdot, wdot, pdot, qdot, rdot, alpha_dot): body accelerations
        (m/s^2), angular accelerations (rad/s^2) and the solved alpha_dot (rad/s).
    """
    vt, alpha, beta, phi, theta, psi, p, q, r = (x[0], x[1], x[2], x[3], x[4], x[5],
                                                  x[6], x[7], x[8])
    fx0, fy0, fz0, fx1, fy1, fz1, l0, m0, n0, l1, m1, n1, hx, hy, hz = fm
    g = K[b + BODY_G]
    ca, sa = math.cos(alpha), math.sin(alpha)
    cb, sb = math.cos(beta), math.sin(beta)
    cph, sph = math.cos(phi), math.sin(phi)
    cth, sth = math.cos(theta), math.sin(theta)
    cps, sps = math.cos(psi), math.sin(psi)
    ub = vt * ca * cb
    vb = vt * sb
    wb = vt * sa * cb
    inv_m = 1.0 / K[b + BODY_MASS]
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
    # moments: the aero and thrust's, and the rotors' -omega x h (S-L eq. 2.4-5)
    lm = l0 + l1 * adot - (q * hz - r * hy)
    mm = m0 + m1 * adot - (r * hx - p * hz)
    nm = n0 + n1 * adot - (p * hy - q * hx)
    vtd = (ub * ud + vb * vd + wb * wd) / vt
    betad = (vd * vt - vb * vtd) / (vt * vt * cb)
    # kinematics (S-L eq. 1.4-4)
    qs_rc = q * sph + r * cph
    phid = p + (sth / cth) * qs_rc
    thetad = q * cph - r * sph
    psid = qs_rc / cth
    c1, c2, c3, c4, c5 = (K[b + BODY_C1], K[b + BODY_C2], K[b + BODY_C3], K[b + BODY_C4],
                          K[b + BODY_C5])
    c6, c7, c8, c9 = K[b + BODY_C6], K[b + BODY_C7], K[b + BODY_C8], K[b + BODY_C9]
    pd = (c1 * r + c2 * p) * q + c3 * lm + c4 * nm
    qd = c5 * p * r - c6 * (p * p - r * r) + c7 * mm
    rd = (c8 * p - c2 * r) * q + c4 * lm + c9 * nm
    # navigation: [xN', yE', -h'] = B^T [u, v, w] (S-L eq. 1.4-10)
    xnd = (ub * cth * cps + vb * (sph * sth * cps - cph * sps)
           + wb * (cph * sth * cps + sph * sps))
    yed = (ub * cth * sps + vb * (sph * sth * sps + cph * cps)
           + wb * (cph * sth * sps - sph * cps))
    hd = ub * sth - vb * sph * cth - wb * cph * cth
    xd[0], xd[1], xd[2], xd[3], xd[4], xd[5] = vtd, adot, betad, phid, thetad, psid
    xd[6], xd[7], xd[8], xd[9], xd[10], xd[11] = pd, qd, rd, xnd, yed, hd
    acc[0], acc[1], acc[2], acc[3], acc[4], acc[5], acc[6] = ud, vd, wd, pd, qd, rd, adot
