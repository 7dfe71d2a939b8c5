"""The route on a run's plots: tracks, circles and the wind on the ground track, and
the cross-track error over time.

Read from ``summary.json`` alone (each route leg's ``route`` record, the initial
wind) and the log's positions, so ``autopilot plot DIR`` redraws them; a run without
route legs draws nothing of this.
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.patches import Circle

from autopilot.analysis.routes import CAPTURE_M, positions, tracks_from_summary
from autopilot.guidance.primitives import Arc
from autopilot.plots.canvas import subplots

_TRACK_STYLE = {"color": "0.35", "linestyle": "--", "linewidth": 1.0}
_TURN_STYLE = {"color": "tab:purple", "linestyle": ":", "linewidth": 1.0}


def _arc_points(arc: Arc, start, end, n: int = 40) -> np.ndarray:
    """(n, 2) points of a partial arc from ``start`` to ``end`` in its turn direction."""
    a0 = math.atan2(start[1] - arc.center[1], start[0] - arc.center[0])
    a1 = math.atan2(end[1] - arc.center[1], end[0] - arc.center[0])
    sweep = (arc.turn * (a1 - a0)) % (2.0 * math.pi)
    ang = a0 + arc.turn * np.linspace(0.0, sweep, n)
    return arc.center + arc.radius * np.column_stack([np.cos(ang), np.sin(ang)])


def draw_routes(ax, summary: dict) -> bool:
    """Draw every route leg's track, point, circle and fly-by turn, and the wind arrow.

    Parameters
    ----------
    ax : matplotlib Axes
        A ground track: east on x, north on y.
    summary : dict
        The run's ``summary.json``.

    Returns
    -------
    bool
        Whether the run had route legs (and something was drawn).
    """
    tracks = tracks_from_summary(summary)
    if not tracks:
        return False
    legs = summary.get("legs") or []
    labelled = set()

    def once(label):
        if label in labelled:
            return None
        labelled.add(label)
        return label
    for k, track in tracks.items():
        rec = legs[k].get("route") or {} if k < len(legs) else {}
        if isinstance(track, Arc):
            ax.add_patch(Circle((track.center[1], track.center[0]), track.radius,
                                fill=False, label=once("loiter circle"), **_TRACK_STYLE))
            ax.plot(track.center[1], track.center[0], "+", color="0.35")
            continue
        ax.plot([track.a[1], track.b[1]], [track.a[0], track.b[0]],
                label=once("route (tracks)"), **_TRACK_STYLE)
        ax.plot(track.b[1], track.b[0], "^", color="0.2", markersize=6,
                label=once("waypoint"))
        turn = rec.get("turn") or {}
        if turn.get("fly_by") and turn.get("radius_m"):
            _draw_turn(ax, track, turn, once)
    _draw_wind(ax, summary)
    return True


def _draw_turn(ax, track, turn: dict, once) -> None:
    """The planned fly-by arc at a track's point (as planned when the leg flew)."""
    d = float(turn["anticipation_m"])
    r = float(turn["radius_m"])
    side = 1 if turn["turn_deg"] > 0 else -1
    start = track.b - d * track.t
    center = start + side * r * track.n
    chi_out = track.course + math.radians(turn["turn_deg"])
    end = track.b + d * np.array([math.cos(chi_out), math.sin(chi_out)])
    pts = _arc_points(Arc(center, r, side), start, end)
    ax.plot(pts[:, 1], pts[:, 0], label=once("planned fly-by turn"), **_TURN_STYLE)


def _draw_wind(ax, summary: dict) -> None:
    """An arrow in the corner showing where the steady wind blows (toward)."""
    wind = (summary.get("initial") or {}).get("wind_ned_mps") or [0.0, 0.0, 0.0]
    try:
        wn, we = float(wind[0]), float(wind[1])
    except (TypeError, ValueError, IndexError):
        return
    speed = math.hypot(wn, we)
    if speed < 0.1:
        return
    frm = (math.degrees(math.atan2(we, wn)) + 180.0) % 360.0
    ax.annotate("", xy=(0.12 + 0.08 * we / speed, 0.88 + 0.08 * wn / speed),
                xytext=(0.12, 0.88), xycoords="axes fraction",
                arrowprops={"arrowstyle": "->", "color": "tab:cyan", "linewidth": 2})
    ax.text(0.12, 0.79, f"wind {speed:.1f} m/s from {frm:.0f} deg",
            transform=ax.transAxes, fontsize=8, color="tab:cyan", ha="center")


def fig_cross_track(data: dict, summary: dict, leg_lines, finish):
    """The cross-track error of every route leg's rows against its track (or None).

    Parameters
    ----------
    data : dict
        The log's columns.
    summary : dict
    leg_lines : callable
        ``leg_lines(ax, data)`` draws the leg switches (the plots' own).
    finish : callable
        ``finish(axes, what)`` adds events, legend, title and caption, returns the
        figure (the plots' own).

    Returns
    -------
    matplotlib Figure or None
    """
    tracks = tracks_from_summary(summary)
    if not tracks:
        return None
    t = np.asarray(data["t_s"])
    err = np.full(t.size, np.nan)
    for k, track in tracks.items():
        rows = np.flatnonzero(np.asarray(data["leg"]) == k)
        if rows.size:
            err[rows] = track.xtrack(positions(data, rows))
    fig, axes = subplots(2, 1, figsize=(8, 6), sharex=True)
    axes[0].plot(t, err, color="tab:blue", linewidth=1.2, label="cross-track (+ right)")
    axes[0].axhspan(-CAPTURE_M, CAPTURE_M, color="tab:green", alpha=0.12,
                    label=f"within {CAPTURE_M:g} m")
    axes[0].set_ylabel("cross-track [m]")
    axes[1].semilogy(t, np.maximum(np.abs(err), 1e-3), color="tab:blue", linewidth=1.0)
    axes[1].set_ylabel("|cross-track| [m]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        leg_lines(ax, data)
    return finish(axes, "cross-track error against each route leg's track")
