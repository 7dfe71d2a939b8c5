"""Plots of a flight log, the counterparts of the paper's Figs. 4 to 9.

:func:`plot_run` reads ``flight.csv`` (and ``summary.json`` when present, for the
mission name and the bounds) from a run directory and writes PNGs into
``plots/``: altitude and airspeed, ground track, the four controls, attitude and
sideslip, MPC step time and iterations. Set points are drawn as dashed lines and
leg switches as dotted vertical lines. Uses matplotlib's Agg backend (headless).
"""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from autopilot.errors import AutopilotError  # noqa: E402
from autopilot.flightlog import BASE_COLUMNS, read_run_log  # noqa: E402

PLOT_FILES = ("altitude_airspeed.png", "ground_track.png", "controls.png",
              "attitude.png", "mpc.png")
_SP_STYLE = {"color": "tab:red", "linestyle": "--", "linewidth": 1.2, "label": "set point"}
_BOUND_STYLE = {"color": "0.4", "linestyle": ":", "linewidth": 1.0}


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


def _leg_lines(ax, data):
    leg = data["leg"]
    switches = np.nonzero(np.diff(leg) != 0)[0] + 1
    for k in switches:
        ax.axvline(data["t_s"][k], color="0.6", linestyle=":", linewidth=1.0)


def _series(ax, data, col, label, sp_col=None, scale=1.0):
    t = data["t_s"]
    ax.plot(t, data[col] * scale, color="tab:blue", linewidth=1.4, label=label)
    if sp_col and sp_col in data and np.any(np.isfinite(data[sp_col])):
        ax.plot(t, data[sp_col] * scale, **_SP_STYLE)
    _leg_lines(ax, data)
    ax.set_ylabel(label)
    ax.grid(True, alpha=0.3)


def _title(summary, what):
    name = summary.get("mission", "flight")
    status = summary.get("status", "")
    tail = "" if status in ("", "complete") else f" [{status}]"
    return f"{name}: {what}{tail}"


def _bounds(summary, key):
    s = summary.get("settings", {})
    lo, hi = s.get(key[0]), s.get(key[1])
    return lo, hi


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
    t = data["t_s"]
    written = []

    def save(fig, name):
        fig.tight_layout()
        path = out / name
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)

    # Fig. 4/5/7 counterparts: altitude and airspeed
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    _series(axes[0], data, "h_m", "altitude h [m]", "h_sp_m")
    _series(axes[1], data, "vt_mps", "airspeed vt [m/s]", "vt_sp_mps")
    axes[0].legend(loc="best", fontsize=8)
    axes[1].set_xlabel("time [s]")
    fig.suptitle(_title(summary, "altitude and airspeed"))
    save(fig, "altitude_airspeed.png")

    # ground track (Figs. 6, 8)
    fig, ax = plt.subplots(figsize=(7, 6))
    ax.plot(data["yE_m"], data["xN_m"], color="tab:blue", linewidth=1.4, label="track")
    ax.plot(data["yE_m"][0], data["xN_m"][0], "o", color="tab:green", label="start")
    ax.plot(data["yE_m"][-1], data["xN_m"][-1], "s", color="tab:red", label="end")
    ax.set_xlabel("east yE [m]")
    ax.set_ylabel("north xN [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    ax.set_title(_title(summary, "ground track"))
    save(fig, "ground_track.png")

    # the four control histories (Fig. 9)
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
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(_title(summary, "controls (S-L signs)"))
    save(fig, "controls.png")

    # attitude and sideslip
    fig, axes = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    _series(axes[0], data, "phi_deg", "bank phi [deg]", "phi_sp_deg")
    _series(axes[1], data, "theta_deg", "pitch theta [deg]", "theta_sp_deg")
    _series(axes[2], data, "psi_deg", "heading psi [deg]", "psi_sp_deg")
    _series(axes[3], data, "beta_deg", "sideslip beta [deg]", "beta_sp_deg")
    axes[2].set_ylim(-5, 365)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(_title(summary, "attitude and sideslip"))
    save(fig, "attitude.png")

    # MPC step time and iterations
    fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    dt_ms = 1e3 * float(s.get("dt_s") or (t[1] - t[0] if t.size > 1 else 0.5))
    _series(axes[0], data, "mpc_ms", "step time [ms]")
    axes[0].axhline(dt_ms, color="tab:red", linestyle="--", linewidth=1.0,
                    label=f"control period {dt_ms:.0f} ms")
    axes[0].legend(loc="best", fontsize=8)
    axes[1].step(t, data["mpc_iters"], where="post", color="tab:blue")
    if s.get("max_iter"):
        axes[1].axhline(s["max_iter"], color="tab:red", linestyle="--", linewidth=1.0,
                        label=f"max_iter {s['max_iter']}")
        axes[1].legend(loc="best", fontsize=8)
    fb = data["fallback"] > 0
    if np.any(fb):
        axes[1].plot(t[fb], data["mpc_iters"][fb], "x", color="tab:red", label="fallback")
    axes[1].set_ylabel("iterations")
    axes[1].set_xlabel("time [s]")
    axes[1].grid(True, alpha=0.3)
    _leg_lines(axes[1], data)
    fig.suptitle(_title(summary, "INL-MPC step time and iterations"))
    save(fig, "mpc.png")
    return written
