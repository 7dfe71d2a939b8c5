"""Plots of a flight log, the counterparts of the paper's Figs. 4 to 9.

:func:`plot_run` reads ``flight.csv`` (and ``summary.json`` when present, for the
mission name, the bounds and the events) from a run directory and writes PNGs into
``plots/``: altitude and airspeed, ground track, the four controls, attitude and
sideslip, MPC step time and iterations (:func:`run_figures` builds them).

What each figure shows (issue 19):

- the true state solid and, with real sensors, the estimate the controller flew on
  beside it (``est_`` columns); ``estimation.png`` draws the estimate's errors, the
  true and the estimated wind, and the offset-free controller's disturbances;
- the set points dashed: the log's set-point columns, i.e. the target the
  controller was given at each step (after an engine failure the glide's: the
  altitude free, the airspeed at best glide), with gaps where it left a state free;
- leg switches as dotted vertical lines, and every event of ``summary.json``'s
  ``events`` (fault start and end, announcement, target change, estimator flag) as a
  dash-dotted line on every time axis, labelled on the figure's first axes;
- the heading continuous (unwrapped, ticks labelled modulo 360): a heading that
  wobbles about north draws as a wobble, not as swings of 360 deg;
- the step-time axis scaled to the step times (the control period marked when it
  fits, named when it is off the scale), integer ticks for the iterations;
- a caption line naming the mission (and its file) and the aircraft
  (``summary.json``'s ``aircraft``, ``c172p`` when absent).

Uses matplotlib's Agg backend (headless).
"""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.ticker import FuncFormatter, MaxNLocator  # noqa: E402
from matplotlib.transforms import blended_transform_factory  # noqa: E402

from autopilot.errors import AutopilotError  # noqa: E402
from autopilot.flightlog import BASE_COLUMNS, STATE_COLUMNS, read_run_log  # noqa: E402
from autopilot.routeplots import draw_routes, fig_cross_track  # noqa: E402
from autopilot.states import wrap_180  # noqa: E402

PLOT_FILES = ("altitude_airspeed.png", "ground_track.png", "controls.png",
              "attitude.png", "mpc.png", "estimation.png")
#: the plot a run with route legs adds (:mod:`autopilot.routeplots`)
ROUTE_PLOT_FILES = ("cross_track.png",)
_SP_STYLE = {"color": "tab:red", "linestyle": "--", "linewidth": 1.2,
             "drawstyle": "steps-post", "label": "set point (target flown)"}
_BOUND_STYLE = {"color": "0.4", "linestyle": ":", "linewidth": 1.0}
_EST_STYLE = {"color": "tab:orange", "linewidth": 0.9, "alpha": 0.9,
              "label": "estimate (what the controller flew on)"}


def load_run(run_dir: Path):
    """A run's log columns and its summary (``{}`` when missing or foreign).

    Parameters
    ----------
    run_dir : Path
        A directory written by ``autopilot fly``.

    Returns
    -------
    data : dict
        Column arrays (:func:`autopilot.flightlog.read_run_log`).
    summary : dict

    Raises
    ------
    AutopilotError
        One line when the directory, its log or a column is missing.
    """
    data = read_run_log(run_dir)
    missing = [c for c in BASE_COLUMNS if c not in data]
    if missing:
        raise AutopilotError(f"{run_dir / 'flight.csv'}: missing columns "
                             f"{', '.join(missing)}; allowed: a flight.csv written by "
                             "'autopilot fly'")
    summary = {}
    s_path = run_dir / "summary.json"
    if s_path.is_file():
        try:
            summary = json.loads(s_path.read_text())
        except (ValueError, UnicodeDecodeError):
            summary = {}
    if not isinstance(summary, dict):  # a foreign summary.json: plot without it
        summary = {}
    return data, summary


#: the aircraft a summary without an ``aircraft`` key flew (every run before the key)
DEFAULT_AIRCRAFT = "c172p"
#: colour of each event kind of ``summary.json``'s ``events``
EVENT_COLOURS = {"start": "tab:red", "end": "tab:red", "announce": "tab:purple",
                 "target": "tab:green", "estimator": "tab:orange"}
#: the artists' gid of the event lines, their labels and the caption (tests find them)
EVENT_GID, CAPTION_GID = "event", "caption"
#: head room of the step-time axis over the largest step time
STEP_TIME_HEADROOM = 1.15


# ---------------------------------------------------------------------------------
# Pieces every time plot shares (the overlays use them too)
# ---------------------------------------------------------------------------------

def heading_continuous(psi_deg):
    """A logged heading (0..360) as a continuous series (unwrapped, degrees).

    Parameters
    ----------
    psi_deg : array

    Returns
    -------
    ndarray
        The heading plus whole turns, so that no two samples differ by more than
        180 deg; starts in [0, 360).
    """
    psi = np.asarray(psi_deg, dtype=float)
    if psi.size == 0:
        return psi
    return np.degrees(np.unwrap(np.radians(psi)))


def heading_setpoint_drawn(psi_drawn, psi_deg, sp_deg):
    """A heading set point drawn next to the continuous heading it is flown from.

    Each sample is put on the turn of ``psi_drawn`` nearest to it (the set point plus
    the whole turns that bring it within 180 deg of the heading drawn).

    Parameters
    ----------
    psi_drawn : array
        :func:`heading_continuous` of ``psi_deg``.
    psi_deg, sp_deg : arrays
        The logged heading and set point (NaN where none).

    Returns
    -------
    ndarray
    """
    return np.asarray(psi_drawn, dtype=float) + wrap_180(np.asarray(sp_deg, dtype=float)
                                                         - np.asarray(psi_deg, dtype=float))


def heading_axis(ax) -> None:
    """Label a continuous heading axis by compass heading (ticks modulo 360)."""
    ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _pos: f"{v % 360.0:g}"))


def caption_text(summaries) -> str:
    """The caption of a figure: the mission(s) (and file) and the aircraft.

    Parameters
    ----------
    summaries : sequence of dict
        The runs' ``summary.json`` (``{}`` when missing).

    Returns
    -------
    str
    """
    missions, aircraft = [], []
    for s in summaries:
        name = str(s.get("mission") or "flight")
        if s.get("mission_file"):
            name += f" ({s['mission_file']})"
        if name not in missions:
            missions.append(name)
        a = str(s.get("aircraft") or DEFAULT_AIRCRAFT)
        if a not in aircraft:
            aircraft.append(a)
    what = "mission" if len(missions) == 1 else "missions"
    return (f"{what} {', '.join(missions)}; aircraft {', '.join(aircraft)}")


def add_caption(fig, text: str) -> None:
    """Write the caption line at the foot of a figure."""
    fig.text(0.005, 0.004, text, fontsize=7, color="0.3", ha="left", va="bottom",
             gid=CAPTION_GID)


def save_figure(fig, path: Path, dpi: int = 110) -> None:
    """Lay out (leaving the caption its line), save and close a figure."""
    fig.tight_layout(rect=(0.0, 0.03, 1.0, 1.0))
    fig.savefig(path, dpi=dpi)
    plt.close(fig)


def _event_label(ev: dict, faults) -> str:
    kind = str(ev.get("kind", ""))
    i = ev.get("fault")
    if isinstance(i, int) and 0 <= i < len(faults) and isinstance(faults[i], dict):
        return f"{faults[i].get('kind', 'fault')} {kind}"
    if kind == "estimator":
        return f"estimator {str(ev.get('what', '')).split(':')[0]}"
    return kind


def mark_events(ax, summary: dict, colour=None, labels: bool = False) -> list:
    """Draw the run's events (``summary['events']``) as vertical lines on a time axis.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    summary : dict
        The run's summary (``events``, ``faults``).
    colour : optional
        One colour for every line (an overlay's run colour); default by kind
        (:data:`EVENT_COLOURS`).
    labels : bool
        Also write each event's short name at the top of the axes.

    Returns
    -------
    list of str
        The kinds drawn, in order of first appearance.
    """
    events = summary.get("events") if isinstance(summary.get("events"), list) else []
    faults = summary.get("faults") if isinstance(summary.get("faults"), list) else []
    kinds, names = [], {}
    for ev in events:
        if not isinstance(ev, dict) or not isinstance(ev.get("t_s"), (int, float)):
            continue
        kind = str(ev.get("kind", ""))
        ax.axvline(float(ev["t_s"]), color=colour or EVENT_COLOURS.get(kind, "0.3"),
                   linestyle="-.", linewidth=0.9, alpha=0.8, gid=EVENT_GID)
        names.setdefault(float(ev["t_s"]), []).append(_event_label(ev, faults))
        if kind not in kinds:
            kinds.append(kind)
    if labels:  # one label per time: events of the same step share it
        trans = blended_transform_factory(ax.transData, ax.transAxes)
        for t_s, texts in names.items():
            ax.text(t_s, 0.98, " " + ", ".join(dict.fromkeys(texts)), transform=trans,
                    rotation=90, fontsize=6, color=colour or "0.2", ha="right", va="top",
                    gid=EVENT_GID)
    return kinds


def event_handles(kinds) -> list:
    """Legend entries for the event kinds drawn (:func:`mark_events`)."""
    return [Line2D([], [], color=EVENT_COLOURS.get(k, "0.3"), linestyle="-.",
                   linewidth=0.9, label=f"event: {k}") for k in kinds]


def scale_step_time(ax, ms, period_ms: float | None, colour="tab:red") -> None:
    """Scale a step-time axis to the step times; mark the control period if it fits.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    ms : array
        Every step time drawn on the axes, ms.
    period_ms : float or None
        The control period; drawn as a line when inside the axis, else named in the
        legend as off the scale.
    colour : optional
    """
    ms = np.asarray(ms, dtype=float)
    top = STEP_TIME_HEADROOM * float(np.nanmax(ms)) if np.any(np.isfinite(ms)) else 1.0
    top = top if top > 0 else 1.0
    ax.set_ylim(0.0, top)
    if period_ms is None:
        return
    if period_ms <= top:
        ax.axhline(period_ms, color=colour, linestyle="--", linewidth=1.0,
                   label=f"control period {period_ms:.0f} ms")
    else:
        ax.plot([], [], " ", label=f"control period {period_ms:.0f} ms (off the scale)")


def integer_ticks(ax) -> None:
    """Whole-number ticks on a count axis (iterations)."""
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))


# ---------------------------------------------------------------------------------
# One run
# ---------------------------------------------------------------------------------

def _leg_lines(ax, data):
    leg = data["leg"]
    switches = np.nonzero(np.diff(leg) != 0)[0] + 1
    for k in switches:
        ax.axvline(data["t_s"][k], color="0.6", linestyle=":", linewidth=1.0)


def _estimate_of(data, col, y=None):
    """The estimate's series of a state column, when it differs from the truth's."""
    est = data.get(f"est_{col}")
    if est is None or not np.any(np.isfinite(est)):
        return None
    truth = data[col]
    if np.array_equal(est, truth, equal_nan=True):
        return None     # ideal sensors: the estimate is the truth
    if y is not None:   # the heading drawn continuous: the estimate on the same branch
        est = y + wrap_180(est - truth)
    return est


def _series(ax, data, col, label, sp_col=None, y=None, sp=None):
    t = data["t_s"]
    ax.plot(t, data[col] if y is None else y, color="tab:blue", linewidth=1.4, label=label)
    est = _estimate_of(data, col, y) if col in STATE_COLUMNS else None
    if est is not None:
        ax.plot(t, est, **_EST_STYLE)
    if sp_col and sp_col in data and np.any(np.isfinite(data[sp_col])):
        ax.plot(t, data[sp_col] if sp is None else sp, **_SP_STYLE)
    _leg_lines(ax, data)
    ax.set_ylabel(label)
    ax.grid(True, alpha=0.3)


def _title(summary, what):
    name = summary.get("mission", "flight")
    status = summary.get("status", "")
    tail = "" if status in ("", "complete") else f" [{status}]"
    return f"{name}: {what}{tail}"


def _time_figure(summary, axes, what):
    """Events on every time axis (named on the first), the legend, the title."""
    fig = axes[0].figure
    kinds = []
    for k, ax in enumerate(axes):
        kinds = mark_events(ax, summary, labels=(k == 0)) or kinds
    handles, _ = axes[0].get_legend_handles_labels()
    axes[0].legend(handles=handles + event_handles(kinds), loc="best", fontsize=7)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(_title(summary, what))
    add_caption(fig, caption_text([summary]))
    return fig


def _fig_altitude_airspeed(data, summary):
    """Figs. 4/5/7 counterparts: altitude and airspeed."""
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    _series(axes[0], data, "h_m", "altitude h [m]", "h_sp_m")
    _series(axes[1], data, "vt_mps", "airspeed vt [m/s]", "vt_sp_mps")
    return _time_figure(summary, axes, "altitude and airspeed")


def _fig_ground_track(data, summary):
    """The ground track (Figs. 6, 8), the events marked where they happened."""
    fig, ax = plt.subplots(figsize=(7, 6))
    ax.plot(data["yE_m"], data["xN_m"], color="tab:blue", linewidth=1.4, label="track")
    routes = draw_routes(ax, summary)          # on top: the route the track was to fly
    ax.plot(data["yE_m"][0], data["xN_m"][0], "o", color="tab:green", label="start")
    ax.plot(data["yE_m"][-1], data["xN_m"][-1], "s", color="tab:red", label="end")
    events = summary.get("events") if isinstance(summary.get("events"), list) else []
    t = data["t_s"]
    for ev in events:
        if isinstance(ev, dict) and isinstance(ev.get("t_s"), (int, float)):
            k = min(int(np.searchsorted(t, float(ev["t_s"]) - 1e-9)), t.size - 1)
            ax.plot(data["yE_m"][k], data["xN_m"][k], "D", markersize=5, gid=EVENT_GID,
                    color=EVENT_COLOURS.get(str(ev.get("kind")), "0.3"))
    ax.set_xlabel("east yE [m]")
    ax.set_ylabel("north xN [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    what = "ground track" + (" and route" if routes else "")
    ax.set_title(_title(summary, what + (" (diamonds: events)" if events else "")))
    add_caption(fig, caption_text([summary]))
    return fig


def _fig_controls(data, summary):
    """The four control histories (Fig. 9) with the input bounds near the data."""
    fig, axes = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    s = summary.get("settings", {})
    for j, (col, label) in enumerate((("thtl", "throttle [0..1]"),
                                      ("de_deg", "elevator de [deg]"),
                                      ("da_deg", "aileron da [deg]"),
                                      ("dr_deg", "rudder dr [deg]"))):
        _series(axes[j], data, col, label)
        lo, hi = (s.get("u_min") or [None] * 4)[j], (s.get("u_max") or [None] * 4)[j]
        for b in (lo, hi):
            if b is not None and np.nanmin(data[col]) - 0.5 * abs(b) < b < \
                    np.nanmax(data[col]) + 0.5 * abs(b) + 1:
                axes[j].axhline(b, **_BOUND_STYLE)
    return _time_figure(summary, axes, "controls (S-L signs)")


def _fig_attitude(data, summary):
    """Bank, pitch, the continuous heading and sideslip."""
    fig, axes = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    _series(axes[0], data, "phi_deg", "bank phi [deg]", "phi_sp_deg")
    _series(axes[1], data, "theta_deg", "pitch theta [deg]", "theta_sp_deg")
    psi = heading_continuous(data["psi_deg"])
    sp = (heading_setpoint_drawn(psi, data["psi_deg"], data["psi_sp_deg"])
          if "psi_sp_deg" in data else None)
    _series(axes[2], data, "psi_deg", "heading psi [deg]", "psi_sp_deg", y=psi, sp=sp)
    heading_axis(axes[2])
    _series(axes[3], data, "beta_deg", "sideslip beta [deg]", "beta_sp_deg")
    return _time_figure(summary, axes, "attitude and sideslip")


def _fig_mpc(data, summary):
    """Controller step time (axis scaled to it) and iterations (whole ticks)."""
    fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    t = data["t_s"]
    s = summary.get("settings", {})
    dt_ms = 1e3 * float(s.get("dt_s") or (t[1] - t[0] if t.size > 1 else 0.5))
    _series(axes[0], data, "mpc_ms", "step time [ms]")
    scale_step_time(axes[0], data["mpc_ms"], dt_ms)
    axes[1].step(t, data["mpc_iters"], where="post", color="tab:blue")
    top = float(np.nanmax(data["mpc_iters"])) if t.size else 1.0
    if s.get("max_iter"):
        axes[1].axhline(s["max_iter"], color="tab:red", linestyle="--", linewidth=1.0,
                        label=f"max_iter {s['max_iter']}")
        top = max(top, float(s["max_iter"]))
    fb = data["fallback"] > 0
    if np.any(fb):
        axes[1].plot(t[fb], data["mpc_iters"][fb], "x", color="tab:red", label="fallback")
    if axes[1].get_legend_handles_labels()[0]:
        axes[1].legend(loc="lower right", fontsize=8)
    axes[1].set_ylim(0.0, top + 0.5)
    integer_ticks(axes[1])
    axes[1].set_ylabel("iterations")
    axes[1].grid(True, alpha=0.3)
    _leg_lines(axes[1], data)
    return _time_figure(summary, axes, "INL-MPC step time and iterations")


def _fig_estimation(data, summary):
    """The estimate against the truth: its errors, the wind, the disturbances."""
    fig, axes = plt.subplots(5, 1, figsize=(8, 11), sharex=True)
    t = data["t_s"]
    have = all(f"est_{c}" in data for c in STATE_COLUMNS)
    for col, colour in (("alpha_deg", "tab:blue"), ("beta_deg", "tab:green"),
                        ("phi_deg", "tab:purple"), ("theta_deg", "tab:brown"),
                        ("psi_deg", "tab:red")):
        if have:
            e = data[f"est_{col}"] - data[col]
            axes[0].plot(t, wrap_180(e) if col == "psi_deg" else e, color=colour,
                         linewidth=1.0, label=col[:-4])
    axes[0].set_ylabel("estimate - truth [deg]")
    for col, colour, label in (("vt_mps", "tab:blue", "vt [m/s]"), ("h_m", "tab:red", "h [m]")):
        if have:
            axes[1].plot(t, data[f"est_{col}"] - data[col], color=colour, linewidth=1.0,
                         label=label)
    axes[1].set_ylabel("estimate - truth\n[m/s], [m]")
    for k, (col, colour) in enumerate((("wind_n_mps", "tab:blue"), ("wind_e_mps", "tab:green"))):
        if col in data and f"est_{col}" in data:
            axes[2].plot(t, data[col], color=colour, linewidth=1.0, alpha=0.6,
                         label=f"wind {'NE'[k]} (true)")
            axes[2].plot(t, data[f"est_{col}"], color=colour, linewidth=1.4, linestyle="--",
                         label=f"wind {'NE'[k]} (estimate)")
    axes[2].set_ylabel("wind [m/s]")
    for col, colour in (("dist_vt_mps2", "tab:blue"), ("dist_alpha_dps", "tab:green"),
                        ("dist_h_mps", "tab:red")):
        if col in data and np.any(np.isfinite(data[col])):
            axes[3].plot(t, data[col], color=colour, linewidth=1.0, label=col[5:])
    for col, colour in (("dist_p_dps2", "tab:orange"), ("dist_q_dps2", "tab:purple"),
                        ("dist_r_dps2", "tab:brown")):
        if col in data and np.any(np.isfinite(data[col])):
            axes[4].plot(t, data[col], color=colour, linewidth=1.0, label=col[5:])
    axes[3].set_ylabel("disturbances\n[m/s^2], [deg/s], [m/s]")
    axes[4].set_ylabel("disturbances\n[deg/s^2]")
    for ax in axes:
        _leg_lines(ax, data)
        ax.grid(True, alpha=0.3)
        if ax is not axes[0] and ax.get_legend_handles_labels()[0]:
            ax.legend(loc="best", fontsize=7)
    if not have:
        axes[0].text(0.5, 0.5, "no estimate in this log", transform=axes[0].transAxes,
                     ha="center")
    return _time_figure(summary, axes, "estimate against truth")


#: the builder of each figure, by file name
_FIGURES = dict(zip(PLOT_FILES, (_fig_altitude_airspeed, _fig_ground_track, _fig_controls,
                                 _fig_attitude, _fig_mpc, _fig_estimation), strict=True))


def run_figures(data: dict, summary: dict) -> dict:
    """The figures of one run, by file name (not saved, not closed).

    A run with route legs (their ``route`` in ``summary.json``) adds
    :data:`ROUTE_PLOT_FILES`: the cross-track error of every route leg's rows.

    Parameters
    ----------
    data : dict
        The run's log columns (:func:`load_run`).
    summary : dict
        Its ``summary.json`` (``{}`` when missing).

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        Keys :data:`PLOT_FILES` (and :data:`ROUTE_PLOT_FILES`).
    """
    figs = {name: build(data, summary) for name, build in _FIGURES.items()}
    fig = fig_cross_track(data, summary, _leg_lines, lambda axes, what: _time_figure(
        summary, axes, what))
    if fig is not None:
        figs[ROUTE_PLOT_FILES[0]] = fig
    return figs


def plot_run(run_dir, out_dir=None) -> list[Path]:
    """Draw every plot of a run from its log.

    Parameters
    ----------
    run_dir : str or Path
        A directory with ``flight.csv`` (written by ``autopilot fly``).
    out_dir : str or Path, optional
        Where the PNGs go (default ``run_dir/plots``).

    Returns
    -------
    list of Path
        The PNG files written (``out_dir/*.png``).

    Raises
    ------
    AutopilotError
        If the directory or its log is missing or unreadable.
    """
    run_dir = Path(run_dir)
    data, summary = load_run(run_dir)
    out = run_dir / "plots" if out_dir is None else Path(out_dir)
    out.mkdir(exist_ok=True)
    written = []
    for name, fig in run_figures(data, summary).items():
        save_figure(fig, out / name)
        written.append(out / name)
    return written
