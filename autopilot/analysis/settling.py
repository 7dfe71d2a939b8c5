"""How a state series met its set point: error, settling, overshoot, the target flown.

Pure functions of arrays (user units, seconds), shared by the leg metrics of
``summary.json`` (:func:`autopilot.analysis.metrics.leg_metrics`) and the envelope judge
(:mod:`autopilot.analysis.criteria`).

Settling: a held state has **settled** when its error stays inside a band
to the end of the target it flew, for at least a dwell time (or from the target's
first row on).  The band is the leg's own settled tolerance for that state when its
``end.settled`` names one, else :data:`SETTLE_BAND`; the dwell is the leg's
``for_s``, else :data:`SETTLE_FOR_S`.  The steady error is the mean error from that
moment on; a state that never settles has none (``"not settled"``).
"""

from __future__ import annotations

import math

import numpy as np

from autopilot.core.states import wrap_pi

#: the settling band of a held state whose leg names no tolerance for it, in the
#: state's user unit (m/s, deg, deg/s, m).  vt 1 m/s, psi 1 deg and beta 1 deg are
#: the envelope floors (autopilot.analysis.criteria.CALM: speed_tol_mps,
#: heading_tol_deg, beta_deg); h 3 m is the paper missions' settled tolerance
#: (missions/climb.yaml, end.settled) and the climb overshoot floor; the other
#: angles and rates take 1 deg and 1 deg/s like psi, the positions 10 m.
SETTLE_BAND = {"vt": 1.0, "alpha": 1.0, "beta": 1.0, "phi": 1.0, "theta": 1.0,
               "psi": 1.0, "p": 1.0, "q": 1.0, "r": 1.0, "xN": 10.0, "yE": 10.0,
               "h": 3.0}
#: how long a state must stay inside its band, to the end of the target, to count as
#: settled when the leg's settled condition gives no ``for_s``: the ``for_s`` of every
#: shipped mission that has one (missions/*.yaml)
SETTLE_FOR_S = 10.0
#: slack on time comparisons, seconds (control steps are floating-point sums)
EPS_S = 1e-6


def state_error(name: str, values_user, sp_user):
    """State minus set point in user units; for psi a continuous series.

    The heading error is wrapped to (-180, 180] and then unwrapped along the series
    (shifted by a whole turn so that its last sample keeps the wrapped value): a
    change that starts at exactly 180 deg would otherwise jump from +180 to -179
    on the first sample and count as an overshoot of ~180 deg.

    Parameters
    ----------
    name : str
        State name (``autopilot.core.states.STATE_NAMES``).
    values_user, sp_user : arrays
        The state and its set point, in the state's user unit.

    Returns
    -------
    ndarray
    """
    err = np.asarray(values_user, dtype=float) - np.asarray(sp_user, dtype=float)
    if name == "psi" and err.size:
        wrapped = np.degrees(wrap_pi(np.radians(err)))
        err = np.degrees(np.unwrap(np.radians(wrapped)))
        err += wrapped[-1] - err[-1]
    return err


def settled_from(t, err, tol) -> float:
    """The earliest time after which |err| <= tol holds to the end of the series.

    Parameters
    ----------
    t, err : arrays
        Times and the error at each (the same length).
    tol : float

    Returns
    -------
    float
        ``t[0]`` if it never leaves the band, inf if it never settles.
    """
    outside = np.flatnonzero(np.abs(err) > tol)
    if outside.size == 0:
        return float(t[0])
    k = outside[-1] + 1
    return float(t[k]) if k < len(t) else math.inf


def settled_at(t, err, band: float, t_end: float, for_s: float) -> float | None:
    """When a state settled: inside ``band`` from then to ``t_end``, for ``for_s``.

    Parameters
    ----------
    t, err : arrays
        Times of the target's rows and the error at each.
    band : float
        Half-width of the band, in the error's unit.
    t_end : float
        When the target stopped being flown (the leg's end, or the end of the log).
    for_s : float
        The dwell: how long the state must stay inside before ``t_end``.

    Returns
    -------
    float or None
        The time it entered the band for good: ``t[0]`` when it never left it
        (however short the series), None when it did not settle.
    """
    t_in = settled_from(t, err, band)
    if t_in == float(t[0]):
        return t_in
    if not math.isfinite(t_in) or t_end - t_in < for_s - EPS_S:
        return None
    return t_in


def overshoot(err) -> float | None:
    """How far past the set point the state went after first crossing it.

    Parameters
    ----------
    err : array
        State minus set point over the leg (heading wrapped).

    Returns
    -------
    float or None
        0 if it never crossed; None for an empty series.
    """
    err = np.asarray(err, dtype=float)
    if err.size == 0:
        return None
    s0 = np.sign(err[0])
    if s0 == 0:
        s0 = np.sign(err[np.nonzero(err)[0][0]]) if np.any(err) else 1.0
    crossed = np.nonzero(np.sign(err) != s0)[0]
    if crossed.size == 0:
        return 0.0
    past = -s0 * err[crossed[0]:]
    return float(max(0.0, np.max(past)))


def target_start(setpoints) -> int:
    """Where the last target of a run of rows starts: the row after the last change.

    Parameters
    ----------
    setpoints : sequence of arrays
        Each set-point column over the rows (NaN where the target leaves the state
        free); a change is a new value or a state held or released.

    Returns
    -------
    int
        Index of the first row of the target flown at the end (0: one target).
    """
    k = 0
    for v in setpoints:
        v = np.asarray(v, dtype=float)
        if v.size < 2:
            continue
        nan = np.isnan(v)
        same = (v[1:] == v[:-1]) | (nan[1:] & nan[:-1])
        changed = np.flatnonzero(~same)
        if changed.size:
            k = max(k, int(changed[-1]) + 1)
    return k
