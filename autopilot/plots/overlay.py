"""Several runs on the same axes (``autopilot plot DIR DIR [...] [--out DIR]``).

The counterparts of the single-run plots (:mod:`autopilot.plots.run`, which stay as they
are): altitude and airspeed, ground track, controls, attitude and sideslip, MPC step
time and iterations, with one colour per run and each run's set points dashed in its
colour. Each run is labelled by its mission, its controller and the settings in which
the runs differ, read from its ``summary.json`` (``settings``, ``cli.controller``,
``cli.set``, ``initial.seed``): e.g. ``heading, inl-mpc, engine_lag_s 0`` against
``heading, inl-mpc, engine_lag_s 1.3``.  As in the single-run plots, each run's
events are dash-dotted lines in its colour on every time axis, the heading is drawn
continuous, the step-time axis is scaled to the step times, the iterations have
whole ticks and a caption names the missions and the aircraft.
"""

from __future__ import annotations

import json
import math
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import matplotlib
from matplotlib.lines import Line2D

from autopilot.core.errors import AutopilotError
from autopilot.core.states import INPUT_NAMES, STATE_NAMES, to_user_units
from autopilot.mission import INPUT_KEY_OF, RATE_KEY_OF, STATE_KEY_OF
from autopilot.plots.canvas import subplots
from autopilot.plots.marks import compass_axis, compass_series, legend_outside, mark_events
from autopilot.plots.route import draw_routes
from autopilot.plots.run import (
    add_caption,
    caption_text,
    integer_ticks,
    load_run,
    save_figure,
    scale_step_time,
)
from autopilot.record.log import check_out_dir

OVERLAY_FILES = ("overlay_altitude_airspeed.png", "overlay_ground_track.png",
                 "overlay_controls.png", "overlay_attitude.png", "overlay_mpc.png")

#: array settings shown element by element in labels: (low, high, element names, keys)
_ARRAY_PAIRS = (("u_min", "u_max", INPUT_NAMES, INPUT_KEY_OF),
                ("udot_min", "udot_max", INPUT_NAMES, RATE_KEY_OF),
                ("x_min", "x_max", STATE_NAMES, STATE_KEY_OF))
_ARRAY_KEYS = frozenset(k for lo, hi, _, _ in _ARRAY_PAIRS for k in (lo, hi)) | {"x_typ"}


@dataclass
class Run:
    """One run directory read for an overlay.

    Attributes
    ----------
    dir : Path
    data : dict
        Log columns.
    summary : dict
        ``summary.json`` (``{}`` when missing).
    label : str
        Legend text (set by :func:`load_runs`).
    """

    dir: Path
    data: dict
    summary: dict
    label: str = ""


def _g(v) -> str:
    return f"{float(v):g}"


def _user(name: str, v) -> float:
    """A stored state bound (SI, radians; None for infinite) in the user's unit."""
    if v is None:
        return math.nan
    return round(float(to_user_units(name, float(v))), 6)


def _settings_of(summary: dict) -> dict:
    """The settings a run flew with: the summary's, else what ``--set`` changed."""
    s = summary.get("settings")
    if isinstance(s, dict) and s:
        return s
    cli = summary.get("cli") if isinstance(summary.get("cli"), dict) else {}
    return dict(cli.get("set") or {})


def _value_text(v) -> str:
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, (int, float)):
        return _g(v)
    return str(v)


def _bound_text(key: str, lo, hi) -> str:
    if math.isnan(lo) and math.isnan(hi):
        return f"{key} unbounded"
    if math.isnan(lo):
        return f"{key} <= {_g(hi)}"
    if math.isnan(hi):
        return f"{key} >= {_g(lo)}"
    return f"{key} {_g(lo)}..{_g(hi)}"


def _differences(settings: list[dict]) -> list[list[str]]:
    """Per run, the texts of the settings (and bound elements) in which runs differ."""
    out = [[] for _ in settings]
    keys = []
    for s in settings:
        keys += [k for k in s if k not in keys]
    for key in keys:
        have = [i for i, s in enumerate(settings) if key in s]
        values = [settings[i][key] for i in have]
        if key in _ARRAY_KEYS or len(have) < 2 or all(v == values[0] for v in values):
            continue
        for i, v in zip(have, values, strict=True):
            out[i].append(f"{key} {_value_text(v)}")
    for lo_key, hi_key, names, key_of in _ARRAY_PAIRS:
        have = [i for i, s in enumerate(settings) if isinstance(s.get(lo_key), list)
                and isinstance(s.get(hi_key), list)]
        if len(have) < 2:
            continue
        for j, n in enumerate(names):
            conv = (lambda v, n=n: _user(n, v)) if key_of is STATE_KEY_OF else \
                (lambda v: math.nan if v is None else float(v))
            pairs = [(conv(settings[i][lo_key][j]), conv(settings[i][hi_key][j]))
                     for i in have]
            if all(_same(p, pairs[0]) for p in pairs):
                continue
            for i, (lo, hi) in zip(have, pairs, strict=True):
                out[i].append(_bound_text(key_of[n], lo, hi))
    typ = [i for i, s in enumerate(settings) if isinstance(s.get("x_typ"), list)]
    for j, n in enumerate(STATE_NAMES):
        vals = [_user(n, settings[i]["x_typ"][j]) for i in typ]
        if len(typ) >= 2 and any(not _same((v,), (vals[0],)) for v in vals):
            for i, v in zip(typ, vals, strict=True):
                out[i].append(f"typical {STATE_KEY_OF[n]} {_g(v)}")
    return out


def _same(a, b) -> bool:
    return all((math.isnan(x) and math.isnan(y)) or x == y for x, y in zip(a, b, strict=True))


def _turbulence_seed(summary: dict):
    """The turbulence seed of a run in turbulence (None in calm air: it does nothing)."""
    ini = summary.get("initial")
    if not isinstance(ini, dict) or not ini.get("turbulence_severity"):
        return None
    return ini.get("seed")


def run_labels(summaries: list[dict], dirs: list[Path]) -> list[str]:
    """Legend texts: mission, controller and the settings in which the runs differ.

    Parameters
    ----------
    summaries : list of dict
        Each run's ``summary.json`` (``{}`` when missing).
    dirs : list of Path
        The run directories; a directory's name is added where labels would be equal.

    Returns
    -------
    list of str
    """
    parts = []
    for s, d in zip(summaries, dirs, strict=True):
        cli = s.get("cli") if isinstance(s.get("cli"), dict) else {}
        controller = cli.get("controller") or s.get("controller")
        p = [str(s.get("mission") or d.name)]
        if controller:
            p.append(str(controller))
        parts.append(p)
    diffs = _differences([_settings_of(s) for s in summaries])
    seeds = [_turbulence_seed(s) for s in summaries]
    for p, diff, seed in zip(parts, diffs, seeds, strict=True):
        p += diff
        if seed is not None and len(set(seeds)) > 1:
            p.append(f"seed {seed}")
    labels = [", ".join(p) for p in parts]
    for i, s in enumerate(summaries):
        status = s.get("status")
        if status and status != "complete":
            labels[i] += f" [{status}]"
    counts = Counter(labels)
    return [f"{lab} ({d})" if counts[lab] > 1 else lab
            for lab, d in zip(labels, dirs, strict=True)]


def load_runs(run_dirs) -> list[Run]:
    """Read the run directories of an overlay and label them.

    Parameters
    ----------
    run_dirs : sequence of str or Path
        At least two distinct directories written by ``autopilot fly``.

    Returns
    -------
    list of Run

    Raises
    ------
    AutopilotError
        One line for a missing or foreign directory, or one given twice.
    """
    runs, seen = [], {}
    for d in map(Path, run_dirs):
        key = d.resolve()
        if key in seen:
            raise AutopilotError(f"{d}: given twice (also as {seen[key]}); allowed: "
                                 "distinct run directories")
        seen[key] = d
        data, summary = load_run(d)
        runs.append(Run(dir=d, data=data, summary=summary))
    for run, label in zip(runs, run_labels([r.summary for r in runs],
                                           [r.dir for r in runs]), strict=True):
        run.label = label
    return runs


def _colours(n: int) -> list:
    cycle = matplotlib.rcParams["axes.prop_cycle"].by_key().get("color", ["C0"])
    return [cycle[i % len(cycle)] for i in range(n)]


def _overlay_axes(ax, runs, colours, col, ylabel, sp_col=None, events=True):
    for run, c in zip(runs, colours, strict=True):
        d = run.data
        y, sp = d[col], d.get(sp_col) if sp_col else None
        t = d["t_s"]

        def drawn(v, t=t):
            return compass_series(t, v) if col == "psi_deg" else (t, v)
        ax.plot(*drawn(y), color=c, linewidth=1.3, label=run.label)
        if sp is not None:
            ax.plot(*drawn(sp), color=c, linestyle="--", linewidth=0.9, alpha=0.8,
                    drawstyle="steps-post")
        if events:
            mark_events(ax, run.summary, colour=c)
    if col == "psi_deg":
        compass_axis(ax, [v for ln in ax.get_lines() for v in ln.get_ydata()])
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)


def _legend(ax, runs, colours, with_setpoints=True, extra=()):
    handles = [Line2D([], [], color=c, linewidth=1.3, label=r.label)
               for r, c in zip(runs, colours, strict=True)]
    if with_setpoints:
        handles.append(Line2D([], [], color="0.3", linestyle="--", linewidth=0.9,
                              label="set points (dashed, run's colour)"))
    if any(r.summary.get("events") for r in runs):
        handles.append(Line2D([], [], color="0.3", linestyle="-.", linewidth=0.9,
                              label="events (dash-dotted, run's colour)"))
    legend_outside(ax, handles + list(extra))


def _finish(fig, runs, what, title_of=None):
    (title_of or fig.suptitle)(f"{len(runs)} runs: {what}")
    add_caption(fig, caption_text([r.summary for r in runs]))
    return fig


def _fig_altitude_airspeed(runs, cols):
    fig, axes = subplots(2, 1, figsize=(9, 6.5), sharex=True)
    _overlay_axes(axes[0], runs, cols, "h_m", "altitude h [m]", "h_sp_m")
    _overlay_axes(axes[1], runs, cols, "vt_mps", "airspeed vt [m/s]", "vt_sp_mps")
    _legend(axes[0], runs, cols)
    axes[1].set_xlabel("time [s]")
    return _finish(fig, runs, "altitude and airspeed")


def _fig_ground_track(runs, cols):
    fig, ax = subplots(figsize=(8, 7))
    for run, c in zip(runs, cols, strict=True):
        d = run.data
        ax.plot(d["yE_m"], d["xN_m"], color=c, linewidth=1.3, label=run.label)
        ax.plot(d["yE_m"][0], d["xN_m"][0], "o", color=c)
        ax.plot(d["yE_m"][-1], d["xN_m"][-1], "s", color=c)
    seen = set()
    for run in runs:   # each distinct route once (runs of one mission share theirs)
        key = json.dumps([leg.get("route") for leg in run.summary.get("legs") or []
                          if isinstance(leg, dict)], sort_keys=True, default=str)
        if key not in seen:
            seen.add(key)
            draw_routes(ax, run.summary)
    route_handles = {h.get_label(): h for h in ax.get_legend_handles_labels()[0]
                     if h.get_label() not in {r.label for r in runs}}
    ax.set_xlabel("east yE [m]")
    ax.set_ylabel("north xN [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    _legend(ax, runs, cols, with_setpoints=False, extra=list(route_handles.values()))
    what = "ground track" + (" and route" if route_handles else "")
    return _finish(fig, runs, f"{what} (o start, square end)", ax.set_title)


def _fig_controls(runs, cols):
    fig, axes = subplots(4, 1, figsize=(9, 10), sharex=True)
    for ax, (col, label) in zip(axes, (("thtl", "throttle [0..1]"),
                                       ("de_deg", "elevator de [deg]"),
                                       ("da_deg", "aileron da [deg]"),
                                       ("dr_deg", "rudder dr [deg]")), strict=True):
        _overlay_axes(ax, runs, cols, col, label)
    _legend(axes[0], runs, cols, with_setpoints=False)
    axes[-1].set_xlabel("time [s]")
    return _finish(fig, runs, "controls (S-L signs)")


def _fig_attitude(runs, cols):
    fig, axes = subplots(4, 1, figsize=(9, 10), sharex=True)
    for ax, (col, label, sp) in zip(axes, (
            ("phi_deg", "bank phi [deg]", "phi_sp_deg"),
            ("theta_deg", "pitch theta [deg]", "theta_sp_deg"),
            ("psi_deg", "heading psi [deg]", "psi_sp_deg"),
            ("beta_deg", "sideslip beta [deg]", "beta_sp_deg")), strict=True):
        _overlay_axes(ax, runs, cols, col, label, sp)
    _legend(axes[0], runs, cols)
    axes[-1].set_xlabel("time [s]")
    return _finish(fig, runs, "attitude and sideslip")


def _fig_mpc(runs, cols):
    fig, axes = subplots(2, 1, figsize=(9, 5.5), sharex=True)
    _overlay_axes(axes[0], runs, cols, "mpc_ms", "step time [ms]")
    scale_step_time(axes[0], [v for r in runs for v in r.data["mpc_ms"]], None)
    for run, c in zip(runs, cols, strict=True):
        axes[1].step(run.data["t_s"], run.data["mpc_iters"], where="post", color=c)
        mark_events(axes[1], run.summary, colour=c)
    integer_ticks(axes[1])
    axes[1].set_ylabel("iterations")
    axes[1].set_xlabel("time [s]")
    axes[1].grid(True, alpha=0.3)
    _legend(axes[0], runs, cols, with_setpoints=False)
    return _finish(fig, runs, "controller step time and iterations")


def overlay_figures(runs: list[Run]) -> dict:
    """The overlay figures of labelled runs, by file name (not saved).

    Parameters
    ----------
    runs : list of Run
        From :func:`load_runs`.

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        Keys :data:`OVERLAY_FILES`; the first axes of each carries the legend.
    """
    cols = _colours(len(runs))
    builders = (_fig_altitude_airspeed, _fig_ground_track, _fig_controls, _fig_attitude,
                _fig_mpc)
    return {name: build(runs, cols)
            for name, build in zip(OVERLAY_FILES, builders, strict=True)}


def plot_overlay(run_dirs, out_dir) -> list[Path]:
    """Draw the overlays of several runs into ``out_dir``.

    Parameters
    ----------
    run_dirs : sequence of str or Path
        Two or more run directories.
    out_dir : str or Path
        Created if needed; refused if it already holds overlay plots.

    Returns
    -------
    list of Path
        The PNG files written.

    Raises
    ------
    AutopilotError
        One line for a bad run directory or output directory.
    """
    runs = load_runs(run_dirs)  # every run is checked before anything is written
    out = Path(out_dir)
    check_plot_out(out, OVERLAY_FILES)
    written = []
    for name, fig in overlay_figures(runs).items():
        save_figure(fig, out / name)
        written.append(out / name)
    return written


def check_plot_out(out: Path, names) -> None:
    """Refuse an ``--out`` for plots that is a file, cannot be made or holds them already.

    Parameters
    ----------
    out : Path
    names : sequence of str
        The files that would be written there.

    Raises
    ------
    AutopilotError
    """
    held = [n for n in names if (out / n).exists()] if out.is_dir() else []
    if held:
        raise AutopilotError(f"--out {out}: already holds {held[0]}; allowed: a new "
                             "directory or one without these plots, so none is overwritten")
    check_out_dir(out, holds=())
