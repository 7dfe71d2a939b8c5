"""Table lookups of the model, compiled: JSBSim's FGTable semantics.

``interp1``: linear, clamped outside the breakpoints (FGTable).  ``interp3``:
trilinear on a rectilinear grid, clamped on the first two axes; the third (the rpm
table's throttle) extrapolates linearly, because the controller sits on the throttle
bounds 0 and 1 for long stretches and a clamped table there would halve the
central-difference derivative d rpm / d throttle (one side flat).  The data layout is
``autopilot.model.layout``'s.
"""

from .jit import jit
from .layout import RPM_A, RPM_B, RPM_C, RPM_NA, RPM_NB, RPM_NC, RPM_V


@jit
def bisect_right(K, start, n, x):
    """Index of the first of ``K[start:start+n]`` greater than x (Python's bisect_right)."""
    lo, hi = 0, n
    while lo < hi:
        mid = (lo + hi) // 2
        if x < K[start + mid]:
            hi = mid
        else:
            lo = mid + 1
    return lo


@jit
def interp1(K, I, t, x):
    """Value of 1-D table ``t`` at x (linear, clamped at both ends)."""
    s = I[2 * t]
    n = I[2 * t + 1]
    if x <= K[s]:
        return K[s + n]
    if x >= K[s + n - 1]:
        return K[s + 2 * n - 1]
    i = bisect_right(K, s, n, x) - 1
    return K[s + n + i] + K[s + 2 * n + i] * (x - K[s + i])


@jit
def _locate(K, start, n, x, extrapolate):
    """Cell index and fraction of x on an axis, the fraction clamped unless extrapolating."""
    i = bisect_right(K, start, n, x) - 1
    if i < 0:
        i = 0
    elif i > n - 2:
        i = n - 2
    t = (x - K[start + i]) / (K[start + i + 1] - K[start + i])
    if not extrapolate:
        if t < 0.0:
            t = 0.0
        elif t > 1.0:
            t = 1.0
    return i, t


@jit
def interp3(K, I, a, b, c):
    """The rpm table at (h_m, u_mps, thtl): trilinear, throttle axis extrapolated."""
    nb, nc = I[RPM_NB], I[RPM_NC]
    i, ta = _locate(K, I[RPM_A], I[RPM_NA], a, False)
    j, tb = _locate(K, I[RPM_B], nb, b, False)
    k, tc = _locate(K, I[RPM_C], nc, c, True)
    v = I[RPM_V]
    r00 = v + (i * nb + j) * nc + k           # v[i][j][k]
    r01 = r00 + nc                            # v[i][j+1][k]
    r10 = r00 + nb * nc                       # v[i+1][j][k]
    r11 = r10 + nc                            # v[i+1][j+1][k]
    c00 = K[r00] + (K[r00 + 1] - K[r00]) * tc
    c01 = K[r01] + (K[r01 + 1] - K[r01]) * tc
    c10 = K[r10] + (K[r10 + 1] - K[r10]) * tc
    c11 = K[r11] + (K[r11 + 1] - K[r11]) * tc
    c0 = c00 + (c01 - c00) * tb
    c1 = c10 + (c11 - c10) * tb
    return c0 + (c1 - c0) * ta
