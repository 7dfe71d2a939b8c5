"""How an autopilot should fly a route: the floors, judged from a flight log.

In the style of :mod:`autopilot.analysis.criteria`: every figure measured from ``flight.csv``
(and the mission) against its floor, a :class:`~autopilot.analysis.criteria.Verdict` of
:class:`~autopilot.analysis.criteria.Check` s.  The tracks are rebuilt from the mission and the
log (:func:`autopilot.analysis.routes.leg_tracks`), never taken from the controller.

* **straight segments** (a goto's track), over the rows of the leg that flies it,
  from ``1000 m`` along the track after its start (the capture and the turn onto
  it; ``2000 m`` after a turn sharper than 120 deg, a reversal, which forces an
  overshoot) to ``300 m`` before its point: |cross-track| <= 5 m calm, <= 10 m in
  wind; RMS <= 2 m / 4 m (a row whose position is not a number counts in it, and
  fails it);
* **turns** at waypoints of up to 120 deg: the overshoot past the next track (the
  largest distance beyond it, on the side away from the turn, while the next leg
  flies its first 1000 m) <= 30 m calm, <= 50 m in wind;
* **loiter**, once the aircraft has swept 360 deg around the centre since the leg
  started: |distance to the centre - radius| <= 5 m calm, <= 15 m in wind (a loiter
  of one turn or less has nothing to judge; a longer one that never swept 360 deg
  fails);
* every route leg: on a level leg (its altitude set point within 1 m of the
  altitude at its start) |h - h_sp| <= 10 m; |phi| <= the bank limit
  (:func:`autopilot.mission.targets.route_bank_limit`) + 5 deg calm, + 10 deg in
  wind; |beta| <= 1 deg calm; no fallbacks; and the mission complete.

"In wind" is a mission with a steady wind or turbulence (the routes have floors for
calm air and for a 10 m/s steady wind; :data:`WIND` is used for both).
"""

from __future__ import annotations

import math

import numpy as np

from autopilot.analysis.criteria import Check, Verdict
from autopilot.analysis.routes import cross_track, leg_rows, leg_tracks, positions
from autopilot.guidance.primitives import Line
from autopilot.guidance.turns import TURN_SLACK_RAD
from autopilot.mission import Mission
from autopilot.mission.legs import Goto, Loiter
from autopilot.mission.targets import route_bank_limit

#: the floors in calm air and in wind
CALM = {"straight_max_m": 5.0, "straight_rms_m": 2.0, "turn_overshoot_m": 30.0,
        "loiter_m": 5.0, "level_h_m": 10.0, "bank_over_limit_deg": 5.0, "beta_deg": 1.0}
WIND = {"straight_max_m": 10.0, "straight_rms_m": 4.0, "turn_overshoot_m": 50.0,
        "loiter_m": 15.0, "level_h_m": 10.0, "bank_over_limit_deg": 10.0,
        "beta_deg": math.inf}
#: where a segment's straight part begins (after its start) and ends (before its
#: point), m; and where it begins after a sharp turn
STRAIGHT_FROM_M, STRAIGHT_TO_END_M, STRAIGHT_FROM_SHARP_M = 1000.0, 300.0, 2000.0
#: turns sharper than this are reversals, deg
SHARP_TURN_DEG = 120.0


def in_wind(mission: Mission) -> bool:
    """Whether a mission flies in wind (a steady wind over 0.5 m/s, or turbulence)."""
    w = np.asarray(mission.initial.wind_ned_mps, dtype=float)
    return bool(np.hypot(w[0], w[1]) > 0.5 or mission.initial.turbulence_severity > 0)


def turn_at_start(mission: Mission, tracks: dict, i: int) -> float | None:
    """The signed turn (rad, + right) from leg i-1's track onto leg i's, or None."""
    if i - 1 not in tracks or i not in tracks:
        return None
    a, b = tracks[i - 1], tracks[i]
    if not (isinstance(a, Line) and isinstance(b, Line)):
        return None
    return math.remainder(b.course - a.course, 2.0 * math.pi)


def judge(mission: Mission, log: dict, complete: bool | None = None,
          floors: dict | None = None) -> Verdict:
    """the route floors on a flown mission.

    Parameters
    ----------
    mission : Mission
    log : dict
        ``flight.csv`` columns (:func:`autopilot.record.log.read_log`).
    complete : bool, optional
        Whether the flight completed (``summary.json``'s ``complete``); None: judged
        from the log (every leg has rows).
    floors : dict, optional
        Default :data:`CALM` or :data:`WIND` (:func:`in_wind`).

    Returns
    -------
    Verdict
    """
    f = floors if floors is not None else (WIND if in_wind(mission) else CALM)
    v = Verdict()
    tracks = leg_tracks(mission, log)
    for i, leg in enumerate(mission.legs):
        rows = leg_rows(log, i)
        if leg.route is None or rows.size == 0:
            continue

        def add(what, measured, floor, unit="", name=leg.name):
            v.checks.append(Check(name, what, float(measured), float(floor), unit))
        track = tracks.get(i)
        if isinstance(leg.route, Goto) and track is not None:
            _straight_checks(add, mission, tracks, log, i, rows, f)
        if isinstance(leg.route, Loiter):
            _loiter_check(add, leg, log, rows, f)
        _leg_checks(add, mission, leg, log, rows, f)
    if complete is None:
        complete = all(leg_rows(log, i).size for i in range(len(mission.legs)))
    v.checks.append(Check("mission", "complete (0 = yes)", 0.0 if complete else 1.0, 0.0))
    return v


def _straight_checks(add, mission, tracks, log, i, rows, f) -> None:
    track = tracks[i]
    turn_in = turn_at_start(mission, tracks, i)
    sharp = turn_in is not None and abs(turn_in) > math.radians(SHARP_TURN_DEG) + TURN_SLACK_RAD
    start = STRAIGHT_FROM_SHARP_M if sharp else STRAIGHT_FROM_M
    along = track.along(positions(log, rows))
    # a row whose position is not a number is nowhere along the track: judged with the
    # straight part, whose figures it then makes NaN (failed), not left out
    win = rows[((along >= start) & (along <= track.length - STRAIGHT_TO_END_M))
               | ~np.isfinite(along)]
    if win.size:
        e = cross_track(track, log, win)
        add(f"straight |xtrack| max ({start:g} m to {STRAIGHT_TO_END_M:g} m before)",
            np.max(np.abs(e)), f["straight_max_m"], "m")
        add("straight xtrack RMS", np.sqrt(np.mean(e * e)), f["straight_rms_m"], "m")
    if turn_in is not None and not sharp and abs(turn_in) > math.radians(1.0):
        early = rows[along < STRAIGHT_FROM_M]
        if early.size:
            past = -np.sign(turn_in) * cross_track(track, log, early)
            add(f"turn of {math.degrees(abs(turn_in)):.0f} deg: overshoot past the track",
                max(0.0, float(np.max(past))), f["turn_overshoot_m"], "m")


def _loiter_check(add, leg, log, rows, f) -> None:
    route, end = leg.route, leg.end
    circle_s = 2.0 * math.pi * route.radius_m / max(leg.setpoints.get("vt", 45.0), 1.0)
    longer = (end.turns or 0.0) > 1.0 or (end.duration_s or 0.0) >= 1.5 * circle_s
    d = positions(log, rows) - route.point
    theta = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
    swept = route.turn * (theta - theta[0])
    after = np.flatnonzero(swept >= 2.0 * math.pi)
    if after.size:
        err = np.hypot(d[after, 0], d[after, 1]) - route.radius_m
        add("loiter |r - R| max after 360 deg", np.max(np.abs(err)), f["loiter_m"], "m")
    elif longer:     # a loiter meant to go on past one circle that did not get there
        add("loiter swept 360 deg (0 = yes)", 1.0, 0.0)


def _leg_checks(add, mission, leg, log, rows, f) -> None:
    h = np.asarray(log["h_m"])[rows]
    if "h" in leg.setpoints and abs(leg.setpoints["h"] - h[0]) <= 1.0:
        add("level |h - h_sp| max", np.max(np.abs(h - leg.setpoints["h"])), f["level_h_m"],
            "m")
    limit, _ = route_bank_limit(leg, mission.settings)
    add("|phi| max", np.max(np.abs(np.asarray(log["phi_deg"])[rows])),
        math.degrees(limit) + f["bank_over_limit_deg"], "deg")
    if math.isfinite(f["beta_deg"]):
        add("|beta| max", np.max(np.abs(np.asarray(log["beta_deg"])[rows])), f["beta_deg"],
            "deg")
    add("fallbacks", np.nansum(np.asarray(log["fallback"])[rows]), 0)
