"""The estimator's compiled period loop and its output predictor.

:func:`run_period` processes, in time order, the buffered IMU rows and measurement
rows up to the fusion horizon; :func:`output` carries the filter forward to the
newest IMU sample and turns it into the controller's 12-state.
"""

from __future__ import annotations

import math

from autopilot.core.jit import jit
from autopilot.estimation.aero_aid import fuse_aero
from autopilot.estimation.fusion import flag, fuse_event
from autopilot.estimation.ins import (
    air_body,
    dcm,
    euler,
    predict_cov,
    predict_state,
    vertical_gust,
)
from autopilot.estimation.layout import (
    A_ACCEL,
    A_GUST,
    A_GYRO,
    A_N,
    A_SUM_FY,
    A_SUM_FZ,
    A_SUM_P,
    A_SUM_Q,
    A_SUM_R,
    A_T,
    A_T_AID,
    H_SEEN,
    H_STATUS,
    N_ERR,
    P_AID_INTERVAL_S,
    P_G,
    P_GPS_TIMEOUT_S,
    S_GPS,
    S_PITOT,
    ST_LOST,
    ST_OK,
    XS_BG,
    XS_POS,
)

#: times are compared to this, s
T_EPS = 1e-7


@jit
def run_period(xs, P, hs, acc, imu, n_imu, ev, n_ev, t_h, prm, FT, S, T, col, row, R,
               va, H, H2, w, dv, d):
    """Process, in time order, every IMU row and measurement up to the horizon t_h.

    IMU rows predict (the gyro and accelerometer of a row act over the interval
    that ends at its time; a NaN axis keeps the last good value), the aerodynamic
    aid is fused every ``P_AID_INTERVAL_S``, and each measurement is fused after
    the prediction to its time.  Returns how many IMU rows and measurement rows
    were used (the rest wait for the next call).
    """
    i = 0
    e = 0
    g = prm[P_G]
    while i < n_imu and imu[i, 0] <= t_h + T_EPS:
        t_i = imu[i, 0]
        for k in range(3):
            if math.isfinite(imu[i, 1 + k]):
                acc[A_GYRO + k] = imu[i, 1 + k]
            if math.isfinite(imu[i, 4 + k]):
                acc[A_ACCEL + k] = imu[i, 4 + k]
        dt = t_i - acc[A_T]
        if dt > 0.0:
            hold = hs[S_GPS, H_STATUS] != ST_OK or hs[S_PITOT, H_STATUS] != ST_OK
            fx, fy, fz = predict_state(xs, acc[A_GYRO:A_GYRO + 3], acc[A_ACCEL:A_ACCEL + 3],
                                       dt, g, R)
            va[0], va[1], va[2] = fx, fy, fz
            predict_cov(P, R, va, dt, prm, hold, acc[A_GUST], S, T, col, row)
            vertical_gust(xs, P, dt, prm, acc[A_GUST])
            acc[A_T] = t_i
        acc[A_SUM_FY] += imu[i, 5]
        acc[A_SUM_FZ] += imu[i, 6]
        acc[A_SUM_P] += acc[A_GYRO]
        acc[A_SUM_Q] += acc[A_GYRO + 1]
        acc[A_SUM_R] += acc[A_GYRO + 2]
        acc[A_N] += 1.0
        if t_i - acc[A_T_AID] >= prm[P_AID_INTERVAL_S] - T_EPS:
            fuse_aero(xs, P, hs, acc, imu[i, 7:11], prm, FT, R, va, H, H2, w, dv, d)
        while e < n_ev and ev[e, 0] <= t_i + T_EPS:
            fuse_event(xs, P, hs, ev[e], prm, R, va, H, w)
            e += 1
        i += 1
    if acc[A_T] - hs[S_GPS, H_SEEN] > prm[P_GPS_TIMEOUT_S]:
        flag(hs, S_GPS, ST_LOST, hs[S_GPS, H_SEEN] + prm[P_GPS_TIMEOUT_S])
    for a in range(N_ERR):     # keep P symmetric
        for b in range(a + 1, N_ERR):
            m = 0.5 * (P[a, b] + P[b, a])
            P[a, b] = m
            P[b, a] = m
    return i, e


@jit
def output(xs, t_f, imu, start, n_imu, n_rate, prm, R, va, out, xo):
    """The controller's 12-state at the newest IMU time (returned), from the filter.

    The filter's state (at its time ``t_f``, the fusion horizon) is carried forward
    through the IMU rows ``start:n_imu`` (state only: the output predictor); the
    rates are the mean of the newest ``n_rate`` gyro rows less the bias.  ``out``
    gets [vt, alpha, beta, phi, theta, psi, p, q, r, xN, yE, h]; ``xo`` the
    predicted nominal state.
    """
    xo[:] = xs
    g = prm[P_G]
    t = t_f
    for i in range(start, n_imu):
        dt = imu[i, 0] - t
        if dt > 0.0:
            predict_state(xo, imu[i, 1:4], imu[i, 4:7], dt, g, R)
            t = imu[i, 0]
    dcm(xo, R)
    air_body(xo, R, va)
    vt = math.sqrt(va[0] * va[0] + va[1] * va[1] + va[2] * va[2])
    out[0] = vt
    out[1] = math.atan2(va[2], va[0])
    out[2] = math.asin(max(-1.0, min(1.0, va[1] / vt))) if vt > 0.0 else 0.0
    out[3], out[4], psi = euler(R)
    out[5] = psi % (2.0 * math.pi)
    k0 = max(0, n_imu - n_rate)
    for k in range(3):
        sm = 0.0
        cnt = 0
        for i in range(k0, n_imu):
            if math.isfinite(imu[i, 1 + k]):
                sm += imu[i, 1 + k]
                cnt += 1
        out[6 + k] = (sm / cnt if cnt > 0 else 0.0) - xo[XS_BG + k]
    out[9] = xo[XS_POS]
    out[10] = xo[XS_POS + 1]
    out[11] = -xo[XS_POS + 2]
    return t
