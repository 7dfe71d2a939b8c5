"""Route legs in a flight log: each leg's track, the cross-track error row by row.

What ``summary.json``'s per-leg ``cross_track``, the plots and the route judge
(:mod:`autopilot.analysis.routejudge`) read, all from ``flight.csv`` and the mission alone:

* :func:`leg_tracks`: each route leg's own path, as the sequencer builds it
  (:mod:`autopilot.mission.routing`): a goto's segment from the previous goto point
  (or the position in the leg's first row) to its point, a loiter's circle;
* :func:`cross_track`: the signed cross-track error of a leg's rows against it
  (positive right of the direction of travel, :mod:`autopilot.guidance.path`);
* :func:`cross_track_metrics`: RMS and largest |error| after capture, the first row
  within :data:`CAPTURE_M` of the path.
"""

from __future__ import annotations

import numpy as np

from autopilot.guidance.primitives import Arc, Line
from autopilot.mission import Mission
from autopilot.mission.legs import Goto, Loiter

#: a leg has captured its path once the cross-track error is within this, m (the
#: 10 m floor of the routes in a 10 m/s wind) ...
CAPTURE_M = 10.0
#: ... and its ground track within this of the path's direction, deg (a reversal's
#: next leg starts on its track, flying the other way: not a capture); its figures
#: are taken from then on
CAPTURE_COURSE_DEG = 30.0


def leg_rows(log: dict, index: int) -> np.ndarray:
    """The row indices of leg ``index`` in a log."""
    return np.flatnonzero(np.asarray(log["leg"]) == index)


def positions(log: dict, rows) -> np.ndarray:
    """(k, 2) north, east of the rows, m."""
    return np.column_stack([np.asarray(log["xN_m"])[rows], np.asarray(log["yE_m"])[rows]])


def leg_tracks(mission: Mission, log: dict) -> dict:
    """Each flown route leg's own track: leg index -> Line or Arc.

    A goto's segment starts at the previous goto point when the leg before is a goto,
    else at the position of the leg's first row (where the aircraft was when the leg
    started); a loiter's circle is its centre, radius and direction.
    """
    out = {}
    for i, leg in enumerate(mission.legs):
        rows = leg_rows(log, i)
        if leg.route is None or rows.size == 0:
            continue
        r = leg.route
        if isinstance(r, Loiter):
            out[i] = Arc(r.point, r.radius_m, r.turn)
            continue
        prev = mission.legs[i - 1].route if i > 0 else None
        a = prev.point if isinstance(prev, Goto) else positions(log, rows[:1])[0]
        if np.hypot(*(r.point - a)) < 1.0:
            continue                      # started on its point: no track to measure
        out[i] = Line(a, r.point)
    return out


def track_from_record(route: dict | None):
    """A leg's track from its ``summary.json`` route record (None when it has none).

    The record is the sequencer's (``RouteLeg.record``): a goto's line ``from_ne_m``,
    ``to_ne_m``; a loiter's circle ``center_ne_m``, ``radius_m``, ``direction``.
    """
    if not isinstance(route, dict):
        return None
    try:
        if route.get("kind") == "goto":
            return Line(route["from_ne_m"], route["to_ne_m"])
        if route.get("kind") == "loiter":
            return Arc(route["center_ne_m"], float(route["radius_m"]),
                       1 if route.get("direction") == "right" else -1)
    except (KeyError, TypeError, ValueError):
        return None
    return None


def tracks_from_summary(summary: dict) -> dict:
    """Leg index -> track, for every leg of a summary with a route record."""
    out = {}
    for k, leg in enumerate(summary.get("legs") or []):
        if isinstance(leg, dict):
            track = track_from_record(leg.get("route"))
            if track is not None:
                out[int(leg.get("index", k))] = track
    return out


def cross_track(track, log: dict, rows) -> np.ndarray:
    """The signed cross-track error of rows against a track, m (positive right)."""
    return track.xtrack(positions(log, rows))


def course_error(track, log: dict, rows) -> np.ndarray:
    """The ground track's angle to the track's direction, rad, of consecutive rows.

    The ground track from the positions' differences over time (central differences
    inside, one-sided at the ends), against the direction of travel at each row's
    nearest track point; wrapped to (-pi, pi].  Zero for a single row.
    """
    rows = np.asarray(rows)
    if rows.size < 2:
        return np.zeros(rows.size)
    P = positions(log, rows)
    t = np.asarray(log["t_s"], dtype=float)[rows]
    v = np.column_stack([np.gradient(P[:, 0], t), np.gradient(P[:, 1], t)])
    T = track.tangent(P)
    return np.arctan2(T[:, 0] * v[:, 1] - T[:, 1] * v[:, 0],
                      T[:, 0] * v[:, 0] + T[:, 1] * v[:, 1])


def cross_track_metrics(err, t, t_start_s: float, course_err=None) -> dict:
    """RMS and largest |cross-track| of a leg after it captured its path.

    Parameters
    ----------
    err : (k,) array
        The leg's cross-track errors, m.
    t : (k,) array
        Their times, s.
    t_start_s : float
        The leg's start (mission time).
    course_err : (k,) array, optional
        The ground track's angle to the path (:func:`course_error`), rad: capture also
        asks it within :data:`CAPTURE_COURSE_DEG`.

    Returns
    -------
    dict
        ``captured_at_s`` (since the leg's start: the first row within
        :data:`CAPTURE_M`, heading along the path; None if never), ``rms_m``,
        ``max_abs_m`` (after capture; None if never), ``max_abs_all_m`` (every row).
    """
    err = np.asarray(err, dtype=float)
    ok = np.abs(err) <= CAPTURE_M
    if course_err is not None:
        ok &= np.abs(np.asarray(course_err)) <= np.radians(CAPTURE_COURSE_DEG)
    inside = np.flatnonzero(ok)
    out = {"captured_at_s": None, "rms_m": None, "max_abs_m": None,
           "max_abs_all_m": float(np.max(np.abs(err))) if err.size else None}
    if inside.size:
        k = int(inside[0])
        e = err[k:]
        out.update(captured_at_s=float(t[k] - t_start_s),
                   rms_m=float(np.sqrt(np.mean(e * e))), max_abs_m=float(np.max(np.abs(e))))
    return out
