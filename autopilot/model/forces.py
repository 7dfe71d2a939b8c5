"""Forces and moments of JSBSim's stock Cessna 172 (c172p), compiled.

The aircraft part of the model (``autopilot.model.c172`` lists what is modelled and
what is left out): the body force and the moment about the CG as affine functions of
alpha_dot (see ``autopilot.model.dynamics``) plus the propeller's angular momentum.
Every constant comes from ``K`` (``autopilot.model.layout``, filled from c172.yaml).
"""

from __future__ import annotations

import math

from .jit import jit
from .layout import (
    CBAR,
    CDBETA,
    CDDE,
    CDO,
    CLADOT,
    CLDA,
    CLDE,
    CLDR,
    CLP,
    CLQ,
    CMADOT,
    CMALPHA,
    CMDE,
    CMO,
    CMQ,
    CNDA,
    CNDR,
    CNP,
    CNR,
    CYDR,
    D4,
    D5,
    DISK_AREA,
    IXX_PROP,
    K_ADOT,
    K_ENGINE,
    K_GYRO,
    K_TORQUE,
    K_WASH,
    KPF,
    RX,
    RY,
    RZ,
    SENSE,
    T_CDWBH,
    T_CLB,
    T_CLR,
    T_CLWBH,
    T_CNB,
    T_CP,
    T_CT,
    T_CYB,
    T_CYP,
    T_CYR,
    TY,
    TZ,
    B,
    D,
    S,
)
from .tables import interp1, interp3

DEG = math.pi / 180.0


@jit
def propulsion(K, I, thtl, ub, h, rho):
    """Propeller rpm, thrust, power, induced velocity from the steady power balance.

    The rpm is the rpm table's (engine/propeller steady power balance measured on
    JSBSim) at (h, ub, thtl); T = CT(J) rho n^2 D^4, P = CP(J) rho n^3 D^5 (FGPropeller);
    the induced velocity from momentum theory.  ``K[K_ENGINE] = 0`` is a stopped
    engine: no thrust, torque or angular momentum (the c172p's propeller stops with
    the engine, it does not windmill).

    Returns
    -------
    omega : prop angular speed, rad/s
    thrust : N, along body x
    power : shaft power absorbed by the propeller, W
    v_ind : induced velocity at the disk, m/s
    """
    rpm = interp3(K, I, h, ub, thtl)
    n = rpm / 60.0
    n_safe = n if n > 0.01 else 0.01
    J = ub / (n_safe * K[D])
    thrust = interp1(K, I, T_CT, J) * rho * n * n * K[D4] * K[K_ENGINE]
    power = (interp1(K, I, T_CP, J) * rho * n_safe * n_safe * n_safe * K[D5]
             * K[K_ENGINE])
    vsum = ub * abs(ub) + 2.0 * thrust / (rho * K[DISK_AREA])
    root = 0.5 * math.sqrt(abs(vsum))
    v_ind = -0.5 * ub + (root if vsum > 0.0 else -root)
    return 2.0 * math.pi * n_safe, thrust, power, v_ind


@jit
def forces_moments(K, I, x, thtl, de_deg, da_deg, dr_deg, rho):
    """Body forces and CG moments of the c172p, affine in alpha_dot.

    Parameters
    ----------
    K, I : the model's packed constants (``autopilot.model.layout``)
    x : float array, at least 12 (the state)
    thtl, de_deg, da_deg, dr_deg : float
        The throttle driving the engine and the surfaces, Stevens-Lewis degrees.
    rho : air density, kg/m^3

    Returns
    -------
    tuple of 13
        (Fx0, Fy0, Fz0, Fx1, Fy1, Fz1, L0, M0, N0, L1, M1, N1, h_eng), see
        ``dynamics.eom``.
    """
    vt, alpha, beta, p, q, r, h = x[0], x[1], x[2], x[6], x[7], x[8], x[11]
    de = de_deg * DEG
    da = da_deg * DEG
    dr = dr_deg * DEG
    ail_left = -da  # JSBSim's left-aileron position: + = right roll; S-L +da = left roll
    ca, sa = math.cos(alpha), math.sin(alpha)
    cb, sb = math.cos(beta), math.sin(beta)
    ub = vt * ca * cb
    vb = vt * sb
    wb = vt * sa * cb
    qbar = 0.5 * rho * vt * vt
    qs = qbar * K[S]
    b2v = K[B] / (2.0 * vt)
    c2v = K[CBAR] / (2.0 * vt)

    omega, thrust, power, v_ind = propulsion(K, I, thtl, ub, h, rho)
    vw = ub + 2.0 * v_ind
    k_wash = K[K_WASH]
    wash = k_wash * (0.5 * rho * vw * vw) / qbar + (1.0 - k_wash)

    # wind-axis coefficients (c172p.xml DRAG, SIDE, LIFT)
    cd = (K[CDO] + interp1(K, I, T_CDWBH, alpha) + K[CDDE] * abs(de)
          + K[CDBETA] * abs(beta))
    cy = (interp1(K, I, T_CYB, beta) + K[CYDR] * dr
          + b2v * (interp1(K, I, T_CYP, alpha) * p + interp1(K, I, T_CYR, alpha) * r))
    cl = interp1(K, I, T_CLWBH, alpha) + K[CLDE] * de + K[CLQ] * c2v * q
    cl1 = K[K_ADOT] * K[CLADOT] * c2v          # per rad/s of alpha_dot
    # body-axis moment coefficients about the aero reference point
    croll = (interp1(K, I, T_CLB, beta) + b2v * (K[CLP] * p + interp1(K, I, T_CLR, alpha) * r)
             + K[CLDA] * ail_left + K[CLDR] * dr)
    cm = K[CMO] + K[CMALPHA] * alpha + K[CMQ] * c2v * q + K[CMDE] * wash * de
    cm1 = K[K_ADOT] * K[CMADOT] * c2v
    cn = (interp1(K, I, T_CNB, beta) + b2v * (K[CNP] * p + K[CNR] * r)
          + K[CNDA] * ail_left + K[CNDR] * wash * dr)

    # wind -> body (S-L eq. 2.3-2 transposed; JSBSim mTw2b): F_b = Tw2b (-D, Y, -L)
    dd, yy, ll = -qs * cd, qs * cy, -qs * cl
    fx = ca * cb * dd - ca * sb * yy - sa * ll
    fy = sb * dd + cb * yy
    fz = sa * cb * dd - sa * sb * yy + ca * ll
    ll1 = -qs * cl1
    fx1 = -sa * ll1
    fz1 = ca * ll1
    # moments at the aero reference point, moved to the CG: M_cg = M_rp + r_rp x F
    rx, ry, rz = K[RX], K[RY], K[RZ]
    la = qs * K[B] * croll + ry * fz - rz * fy
    ma = qs * K[CBAR] * cm + rz * fx - rx * fz
    na = qs * K[B] * cn + rx * fy - ry * fx
    l1 = ry * fz1
    m1 = qs * K[CBAR] * cm1 + rz * fx1 - rx * fz1
    n1 = -ry * fx1

    # propeller: thrust at the (P-factor shifted) thruster location, reaction torque
    tang = math.sqrt(vb * vb + wb * wb)
    vax = ub + v_ind
    if tang > 1e-9:
        ang_per_tang = math.atan2(tang, vax) / tang
    else:
        ang_per_tang = 1.0 / vax
    kpf = K[KPF]
    dy = kpf * ang_per_tang * wb           # structural y shift = body y shift
    dz = -kpf * ang_per_tang * vb          # structural z shift (up) -> body z (down)
    ty = K[TY] + dy
    tz = K[TZ] + dz
    sense = K[SENSE]
    lp = -sense * K[K_TORQUE] * power / omega
    mp = tz * thrust
    np_ = -ty * thrust
    h_eng = -sense * K[K_GYRO] * K[IXX_PROP] * omega * K[K_ENGINE]

    return (fx + thrust, fy, fz, fx1, 0.0 * fx1, fz1,
            la + lp, ma + mp, na + np_, l1, m1, n1, h_eng)
