"""Two interchangeable math back ends for the model's single copy of the physics.

The force, moment and equation-of-motion code is written once against a tiny
namespace of operations (``sin``, ``cos``, ``sqrt``, ``interp1``, ``interp3``,
``where`` ...).  ``SCALAR`` implements them with the ``math`` module and ``bisect``
on plain Python floats (fast for the controller's sequential single-point RK4
rollouts, where numpy's per-call overhead dominates); ``NUMPY`` implements them
elementwise on arrays of any shape (one vectorized call over a whole batch).
Both use the same formulas in the same order, so the two paths agree to rounding.

Tables are ``Table1`` (linear, clamped at both ends like JSBSim's FGTable) and
``Table3`` (trilinear on a regular-or-not grid, clamped).
"""

from __future__ import annotations

import math
from bisect import bisect_right
from types import SimpleNamespace

import numpy as np


class Table1:
    """1-D linear table, clamped outside its breakpoints (JSBSim FGTable lookup).

    Parameters
    ----------
    x, y : sequence of float
        Strictly increasing breakpoints and the values there.
    """

    def __init__(self, x, y):
        self.x = [float(v) for v in x]
        self.y = [float(v) for v in y]
        self.slope = [(self.y[i + 1] - self.y[i]) / (self.x[i + 1] - self.x[i])
                      for i in range(len(self.x) - 1)]
        self.xa = np.asarray(self.x)
        self.ya = np.asarray(self.y)
        self.slopea = np.asarray(self.slope)


class Table3:
    """3-D table on a rectilinear grid, trilinear, clamped on each axis.

    Parameters
    ----------
    a, b, c : sequence of float
        Breakpoints of the three axes (strictly increasing).
    v : nested sequence, shape (len(a), len(b), len(c))
        Values.
    extrapolate_c : bool
        Extrapolate linearly past the ends of the third axis instead of clamping.
        For the rpm table's throttle axis: the controller sits on the throttle
        bounds 0 and 1 for long stretches, and a clamped table there would halve
        the central-difference derivative d rpm / d throttle (one side flat).
    """

    def __init__(self, a, b, c, v, extrapolate_c=False):
        self.extrapolate_c = bool(extrapolate_c)
        self.axes = [[float(t) for t in ax] for ax in (a, b, c)]
        self.v = np.asarray(v, dtype=float)
        self.vl = self.v.tolist()
        self.axes_a = [np.asarray(ax) for ax in self.axes]


def _locate(xs, x, extrapolate=False):
    """Cell index and fraction of x in breakpoints xs, clamped unless extrapolating."""
    n = len(xs)
    i = bisect_right(xs, x) - 1
    if i < 0:
        i = 0
    elif i > n - 2:
        i = n - 2
    t = (x - xs[i]) / (xs[i + 1] - xs[i])
    if extrapolate:
        return i, t
    if t < 0.0:
        t = 0.0
    elif t > 1.0:
        t = 1.0
    return i, t


def _interp1_scalar(tab, x):
    xs = tab.x
    if x <= xs[0]:
        return tab.y[0]
    if x >= xs[-1]:
        return tab.y[-1]
    i = bisect_right(xs, x) - 1
    return tab.y[i] + tab.slope[i] * (x - xs[i])


def _interp3_scalar(tab, a, b, c):
    ax, bx, cx = tab.axes
    i, ta = _locate(ax, a)
    j, tb = _locate(bx, b)
    k, tc = _locate(cx, c, tab.extrapolate_c)
    v = tab.vl
    v0, v1 = v[i], v[i + 1]
    c00 = v0[j][k] + (v0[j][k + 1] - v0[j][k]) * tc
    c01 = v0[j + 1][k] + (v0[j + 1][k + 1] - v0[j + 1][k]) * tc
    c10 = v1[j][k] + (v1[j][k + 1] - v1[j][k]) * tc
    c11 = v1[j + 1][k] + (v1[j + 1][k + 1] - v1[j + 1][k]) * tc
    c0 = c00 + (c01 - c00) * tb
    c1 = c10 + (c11 - c10) * tb
    return c0 + (c1 - c0) * ta


def _locate_np(xs, x, extrapolate=False):
    n = xs.shape[0]
    i = np.clip(np.searchsorted(xs, x, side="right") - 1, 0, n - 2)
    t = (x - xs[i]) / (xs[i + 1] - xs[i])
    return i, (t if extrapolate else np.clip(t, 0.0, 1.0))


def _interp1_np(tab, x):
    xs = tab.xa
    i = np.clip(np.searchsorted(xs, x, side="right") - 1, 0, xs.shape[0] - 2)
    y = tab.ya[i] + tab.slopea[i] * (x - xs[i])
    y = np.where(x <= xs[0], tab.ya[0], y)
    return np.where(x >= xs[-1], tab.ya[-1], y)


def _interp3_np(tab, a, b, c):
    ax, bx, cx = tab.axes_a
    i, ta = _locate_np(ax, a)
    j, tb = _locate_np(bx, b)
    k, tc = _locate_np(cx, c, tab.extrapolate_c)
    v = tab.v

    def edge(ii, jj):
        return v[ii, jj, k] + (v[ii, jj, k + 1] - v[ii, jj, k]) * tc

    c00, c01 = edge(i, j), edge(i, j + 1)
    c10, c11 = edge(i + 1, j), edge(i + 1, j + 1)
    c0 = c00 + (c01 - c00) * tb
    c1 = c10 + (c11 - c10) * tb
    return c0 + (c1 - c0) * ta


def _where_scalar(cond, a, b):
    return a if cond else b


#: plain-float back end (math module, bisect lookups)
SCALAR = SimpleNamespace(
    sin=math.sin, cos=math.cos, tan=math.tan, sqrt=math.sqrt, atan2=math.atan2,
    abs=abs, exp=math.exp, pow=math.pow, where=_where_scalar,
    interp1=_interp1_scalar, interp3=_interp3_scalar, pi=math.pi,
)

#: numpy back end: every operation elementwise on arrays of one common shape
NUMPY = SimpleNamespace(
    sin=np.sin, cos=np.cos, tan=np.tan, sqrt=np.sqrt, atan2=np.arctan2,
    abs=np.abs, exp=np.exp, pow=np.power, where=np.where,
    interp1=_interp1_np, interp3=_interp3_np, pi=math.pi,
)
