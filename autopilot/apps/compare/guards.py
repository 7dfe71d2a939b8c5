"""The guards of ``autopilot compare``: one rule for every verdict, one list of them.

Every guarded figure of parts 0 (trim), 1 (derivatives) and 4 (modes) becomes one
line of :func:`guard_lines`: what it is, its value, its limit and its verdict.  The
printed table, ``summary.json``'s ``guards_ok`` and the command's exit code all read
that one list (:func:`guards_pass`), so a line cannot say "ok" while the total says
otherwise, or the other way round.  A value that is missing or not a finite number
(NaN: a state JSBSim could not evaluate, a mode the labelling did not find, a trim
that failed) fails its guard: nothing is passed that was not measured.
"""

from __future__ import annotations

import math
import numbers

from autopilot.apps.compare.names import TRIM_LIMITS


def _finite(value) -> float | None:
    """``value`` as a float, or None when it is missing or not a finite number."""
    if not isinstance(value, numbers.Real) or isinstance(value, bool):
        return None   # None, a string, a flag: not a measured figure
    v = float(value)
    return v if math.isfinite(v) else None


def within(value, limit: float, inclusive: bool = False) -> bool:
    """Whether a guarded value passes: a finite number below its limit.

    Parameters
    ----------
    value : float or None
        The measured figure (an absolute error, a relative error...).
    limit : float
        The guard's limit.
    inclusive : bool
        Pass at the limit itself (``<=``; the trim guards) instead of below it (``<``).

    Returns
    -------
    bool
        False for a value over the limit, and for None or NaN (not measured).
    """
    v = _finite(value)
    if v is None:
        return False
    return v <= limit if inclusive else v < limit


def same_sign(a, b) -> bool:
    """Whether two finite numbers have the same sign (the same stability of a mode);
    False when either is missing or NaN."""
    fa, fb = _finite(a), _finite(b)
    return fa is not None and fb is not None and math.copysign(1.0, fa) == math.copysign(
        1.0, fb)


def guard(value, limit: float, inclusive: bool = False) -> dict:
    """One guard: ``{value, limit, ok}`` with ``ok`` from :func:`within`."""
    return {"value": _finite(value), "limit": float(limit),
            "ok": within(value, limit, inclusive)}


def score_of(value, limit: float) -> float:
    """value / limit, the share of a guard used (<= 1 passes); inf when not measured."""
    v = _finite(value)
    return math.inf if v is None else v / limit


def guard_lines(trim: dict | None, derivative_guards: dict, modes: list) -> list[dict]:
    """Every guard of a comparison as one flat list, in part order.

    Parameters
    ----------
    trim : dict or None
        Part 0 (:func:`autopilot.apps.compare.scenario.trim_comparison`); None: not trimmed
        (its three guards fail).
    derivative_guards : dict
        {"envelope": ..., "log": ...}, each from
        :func:`autopilot.apps.compare.derivatives.derivative_guard`.
    modes : list of dict
        Part 4, one entry per trim (:func:`autopilot.apps.compare.modes.mode_comparison`
        with ``vt_mps``).

    Returns
    -------
    list of dict
        {part, name, value, limit, ok}: ``part`` 0, 1 or 4; ``name`` says which
        figure ("envelope udot_mps2 p95", "35 m/s phugoid omega_n"...).
    """
    lines = []
    for key, limit in TRIM_LIMITS.items():
        g = (trim or {}).get("guards", {}).get(key) or {"value": None, "limit": limit,
                                                         "ok": False}
        lines.append({"part": 0, "name": f"trim {key}", **g})
    for where in ("envelope", "log"):
        for key, g in derivative_guards[where].items():
            if key != "score":
                what, stat = key.rsplit("_", 1)
                lines.append({"part": 1, "name": f"{where} {what} {stat}", **g})
    for m in modes:
        for mode, row in m.items():
            if isinstance(row, dict) and "guards" in row:
                for gname, g in row["guards"].items():
                    lines.append({"part": 4, "name": f"{m['vt_mps']:g} m/s {mode} {gname}",
                                  **g})
    return lines


def guards_pass(lines: list) -> bool:
    """True when there is at least one guard and every one passes (``ok is True``)."""
    return bool(lines) and all(g.get("ok") is True for g in lines)


def failing(lines: list) -> list[str]:
    """The names of the guards that fail, in order."""
    return [g["name"] for g in lines if g.get("ok") is not True]


__all__ = ["failing", "guard", "guard_lines", "guards_pass", "same_sign", "score_of",
           "within"]
