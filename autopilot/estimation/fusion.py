"""The EKF's measurement updates and the sensors' health, compiled.

Every measurement is fused as one scalar at a time (sequential EKF, the
correction injected at once): GPS position and velocity (three axes each), the
barometric altitude (with its bias state), the airspeed ``|v - w|`` and the
magnetometer heading; ``autopilot.estimation.aero_aid`` adds the aerodynamic aid.
docs/sensors.md, "The EKF", has the equations.

Each sensor's health (:mod:`autopilot.estimation.layout`, ``hs``) decides whether a
sample is fused: a NaN is not; a reading that has not changed for ``P_FLAT_S``
while its sensor has noise is frozen; an innovation outside the gate is rejected,
and a sensor whose innovations stay outside for ``P_FAIL_S`` is inconsistent until
they pass again for ``P_READMIT_S``.  An inconsistent barometer is re-zeroed on the
filter's altitude after ``P_BARO_RESET_S`` (its bias state takes the offset).
"""

from __future__ import annotations

import math

from autopilot.core.jit import jit
from autopilot.estimation.ins import air_body, dcm, inject
from autopilot.estimation.layout import (
    E_ATT,
    E_BB,
    E_POS,
    E_VEL,
    E_WIND,
    EV_BARO,
    EV_GPS,
    EV_MAG,
    EV_PITOT,
    H_CHANGED,
    H_FAIL,
    H_FLAG,
    H_LAST,
    H_PASS,
    H_SEEN,
    H_STATUS,
    N_ERR,
    P_BARO_RESET_S,
    P_BB_RESET_VAR,
    P_FAIL_S,
    P_FLAT_S,
    P_GATE2,
    P_NOISY_BARO,
    P_NOISY_GPS,
    P_NOISY_MAG,
    P_NOISY_PITOT,
    P_R_BARO,
    P_R_GPS_H,
    P_R_GPS_V,
    P_R_GPS_VEL,
    P_R_MAG,
    P_R_PITOT,
    P_READMIT_S,
    S_BARO,
    S_GPS,
    S_MAG,
    S_PITOT,
    ST_FROZEN,
    ST_INCONSISTENT,
    ST_NAN,
    ST_OK,
    XS_BB,
    XS_POS,
    XS_VEL,
)

#: times are compared to this, s
T_EPS = 1e-7
#: central-difference step of the side force's Jacobian, m/s
FY_STEP_MPS = 0.01


@jit
def wrap(a):
    """An angle wrapped to [-pi, pi), rad."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@jit
def fuse(xs, P, H, y, r, gate2, w):
    """One scalar EKF update: innovation y, measurement row H, variance r.

    Returns the normalized innovation squared y^2 / S.  Nothing changes when it
    exceeds ``gate2`` (a gate of 0 or below fuses always).  ``w`` is scratch
    (2 x N_ERR); ``w[1]`` gets the correction applied.
    """
    s = r
    for i in range(N_ERR):
        acc = 0.0
        for j in range(N_ERR):
            if H[j] != 0.0:
                acc += P[i, j] * H[j]
        w[0, i] = acc
        s += H[i] * acc
    nis = y * y / s
    if gate2 > 0.0 and nis > gate2:
        return nis
    for i in range(N_ERR):
        w[1, i] = w[0, i] / s * y
    for i in range(N_ERR):
        ki = w[0, i] / s
        for j in range(N_ERR):
            P[i, j] -= ki * w[0, j]
    inject(xs, w[1])
    return nis


@jit
def nis_only(P, H, y, r):
    """y^2 / (H P H' + r) without fusing (for a rejected sensor's re-admission)."""
    s = r
    for i in range(N_ERR):
        if H[i] != 0.0:
            for j in range(N_ERR):
                s += H[i] * P[i, j] * H[j]
    return y * y / s


@jit
def health(hs, k, t, z, noisy, nis, prm):
    """Whether sensor k's sample (reading z, innovation test nis) may be fused."""
    hs[k, H_SEEN] = t
    if not math.isfinite(z):
        flag(hs, k, ST_NAN, t)
        return False
    if abs(z - hs[k, H_LAST]) > 1e-12 * max(1.0, abs(z)):
        hs[k, H_CHANGED] = t
    hs[k, H_LAST] = z
    if noisy and t - hs[k, H_CHANGED] >= prm[P_FLAT_S] - T_EPS:
        flag(hs, k, ST_FROZEN, t)
        hs[k, H_PASS] = -1.0
        return False
    ok = nis <= prm[P_GATE2]
    st = hs[k, H_STATUS]
    if st == ST_FROZEN or st == ST_INCONSISTENT:
        if not ok:
            hs[k, H_PASS] = -1.0
            return False
        if hs[k, H_PASS] < 0.0:
            hs[k, H_PASS] = t
        if t - hs[k, H_PASS] < prm[P_READMIT_S] - T_EPS:
            return False
    elif not ok:
        if hs[k, H_FAIL] < 0.0:
            hs[k, H_FAIL] = t
        if t - hs[k, H_FAIL] >= prm[P_FAIL_S] - T_EPS:
            flag(hs, k, ST_INCONSISTENT, t)
            hs[k, H_PASS] = -1.0
        return False
    hs[k, H_STATUS] = ST_OK
    hs[k, H_FAIL] = -1.0
    hs[k, H_FLAG] = -1.0
    return True


@jit
def flag(hs, k, status, t):
    """Give sensor k the status, remembering when its flag went up."""
    if hs[k, H_STATUS] == ST_OK or hs[k, H_FLAG] < 0.0:
        hs[k, H_FLAG] = t
    hs[k, H_STATUS] = status


@jit
def fuse_gated(xs, P, hs, k, t, z, noisy, H, y, r, prm, w):
    """Fuse one sample of sensor k if its health allows (see :func:`health`)."""
    nis = nis_only(P, H, y, r) if math.isfinite(y) else math.inf
    if health(hs, k, t, z, noisy, nis, prm):
        fuse(xs, P, H, y, r, 0.0, w)
        return True
    return False


@jit
def fuse_gps(xs, P, hs, ev, prm, H, w):
    """The six scalars of a GPS fix (position north, east, altitude; velocity NED)."""
    t = ev[0]
    z = ev[2] + ev[3] + ev[4] + ev[5] + ev[6] + ev[7]   # NaN if any is; changes if any does
    nis_max = 0.0
    for j in range(6):
        H[:] = 0.0
        if j < 2:
            H[E_POS + j] = 1.0
            y, r = ev[2 + j] - xs[XS_POS + j], prm[P_R_GPS_H]
        elif j == 2:
            H[E_POS + 2] = -1.0
            y, r = ev[4] + xs[XS_POS + 2], prm[P_R_GPS_V]
        else:
            H[E_VEL + j - 3] = 1.0
            y, r = ev[2 + j] - xs[XS_VEL + j - 3], prm[P_R_GPS_VEL]
        nis = nis_only(P, H, y, r) if math.isfinite(y) else math.inf
        nis_max = max(nis_max, nis)
    if not health(hs, S_GPS, t, z, prm[P_NOISY_GPS] > 0.0, nis_max, prm):
        return
    for j in range(6):
        H[:] = 0.0
        if j < 2:
            H[E_POS + j] = 1.0
            fuse(xs, P, H, ev[2 + j] - xs[XS_POS + j], prm[P_R_GPS_H], 0.0, w)
        elif j == 2:
            H[E_POS + 2] = -1.0
            fuse(xs, P, H, ev[4] + xs[XS_POS + 2], prm[P_R_GPS_V], 0.0, w)
        else:
            H[E_VEL + j - 3] = 1.0
            fuse(xs, P, H, ev[2 + j] - xs[XS_VEL + j - 3], prm[P_R_GPS_VEL], 0.0, w)


@jit
def fuse_event(xs, P, hs, ev, prm, R, va, H, w):
    """Fuse one measurement row ``[t, kind, v0..v5]``."""
    kind = int(ev[1])
    t, z = ev[0], ev[2]
    if kind == EV_GPS:
        fuse_gps(xs, P, hs, ev, prm, H, w)
        return
    H[:] = 0.0
    if kind == EV_BARO:
        H[E_POS + 2] = -1.0
        H[E_BB] = 1.0
        y = z - (-xs[XS_POS + 2] + xs[XS_BB])
        if not fuse_gated(xs, P, hs, S_BARO, t, z, prm[P_NOISY_BARO] > 0.0, H, y,
                          prm[P_R_BARO], prm, w):
            _baro_reset(xs, P, hs, t, z, prm)
    elif kind == EV_PITOT:
        dcm(xs, R)
        an, ae, ad = air_body(xs, R, va)
        vt = math.sqrt(an * an + ae * ae + ad * ad)
        H[E_VEL], H[E_VEL + 1], H[E_VEL + 2] = an / vt, ae / vt, ad / vt
        H[E_WIND], H[E_WIND + 1], H[E_WIND + 2] = -an / vt, -ae / vt, -ad / vt
        fuse_gated(xs, P, hs, S_PITOT, t, z, prm[P_NOISY_PITOT] > 0.0, H, z - vt,
                   prm[P_R_PITOT], prm, w)
    elif kind == EV_MAG:
        dcm(xs, R)
        n = R[0, 0] * R[0, 0] + R[1, 0] * R[1, 0]
        H[E_ATT] = -R[0, 0] * R[2, 0] / n
        H[E_ATT + 1] = -R[1, 0] * R[2, 0] / n
        H[E_ATT + 2] = 1.0
        y = wrap(z - math.atan2(R[1, 0], R[0, 0]))
        fuse_gated(xs, P, hs, S_MAG, t, z, prm[P_NOISY_MAG] > 0.0, H, y, prm[P_R_MAG],
                   prm, w)


@jit
def _baro_reset(xs, P, hs, t, z, prm):
    """Re-zero an inconsistent barometer on the filter's altitude (GPS healthy)."""
    if (hs[S_BARO, H_STATUS] != ST_INCONSISTENT or hs[S_GPS, H_STATUS] != ST_OK
            or t - hs[S_BARO, H_FLAG] < prm[P_BARO_RESET_S] - T_EPS):
        return
    xs[XS_BB] = z + xs[XS_POS + 2]
    P[E_BB, :] = 0.0
    P[:, E_BB] = 0.0
    P[E_BB, E_BB] = prm[P_BB_RESET_VAR] + P[E_POS + 2, E_POS + 2]
    hs[S_BARO, H_STATUS] = ST_OK
    hs[S_BARO, H_FAIL] = -1.0
    hs[S_BARO, H_FLAG] = -1.0
