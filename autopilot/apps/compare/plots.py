"""PNG plots of a model-vs-plant comparison (``autopilot compare``), drawn headless.

One file per part: ``derivatives.png`` (part 1), ``prediction.png`` (part 2),
``response_<input>.png`` (part 3), ``modes.png`` (part 4), ``simplifications.png``
(part 5).  Everything is drawn from the summary dict alone; the names and limits
come from :mod:`autopilot.apps.compare.names` (never from ``core``, which imports this).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from autopilot.apps.compare.names import (
    ACCEL_KEYS,
    MEDIAN_LIMIT,
    NAMED_MODES,
    P95_LIMIT,
    RESPONSE_INPUTS,
    RESPONSE_STATES,
    STATE_KEYS,
)
from autopilot.mission import STATE_KEY_OF
from autopilot.plots.canvas import subplots

#: fixed margins (figure fractions) of each kind of plot: tight_layout measured every
#: text of a figure by drawing it once more, a third of the plots' time
_MARGINS = {"wide": dict(left=0.07, right=0.98, bottom=0.11, top=0.88, wspace=0.25),
            "grid": dict(left=0.05, right=0.98, bottom=0.06, top=0.93, wspace=0.3,
                         hspace=0.25),
            "column": dict(left=0.09, right=0.98, bottom=0.07, top=0.94, wspace=0.25,
                           hspace=0.12)}


def _save(fig, path: Path, written: list, margins: str = "wide") -> None:
    fig.subplots_adjust(**_MARGINS[margins])
    fig.savefig(path, dpi=100)
    written.append(path)


def plot_derivatives(summary: dict, path: Path, written: list) -> None:
    """Median and p95 of the acceleration errors, envelope and log, against the guards."""
    fig, axes = subplots(1, 2, figsize=(11, 4))
    groups = (("linear", ACCEL_KEYS[:3], "m/s^2"), ("angular", ACCEL_KEYS[3:], "rad/s^2"))
    for ax, (title, keys, unit) in zip(axes, groups, strict=True):
        x = np.arange(len(keys))
        for off, (src, color) in zip((-0.3, -0.1, 0.1, 0.3), (
                ("envelope median", "tab:blue"), ("envelope p95", "tab:cyan"),
                ("log median", "tab:orange"), ("log p95", "tab:red")), strict=True):
            part, stat = src.split()
            vals = [summary["derivatives"][part]["accelerations"][k][stat] for k in keys]
            ax.bar(x + off, vals, width=0.2, color=color, label=src)
        for j, k in enumerate(keys):
            ax.hlines([MEDIAN_LIMIT[k], P95_LIMIT[k]], j - 0.4, j + 0.4, colors="k",
                      linestyles=[":", "--"])
        ax.set_xticks(x, keys)
        ax.set_yscale("log")
        ax.set_ylabel(f"|model - JSBSim|, {unit}")
        ax.set_title(f"{title} accelerations (dotted/dashed: median/p95 guard)")
        ax.legend(fontsize=7)
    _save(fig, path, written)


def plot_prediction(summary: dict, path: Path, written: list) -> None:
    """RMS and max error against look-ahead time for every state."""
    pred = summary["prediction"]
    t = pred["lookahead_s"]
    fig, axes = subplots(3, 4, figsize=(14, 9), sharex=True)
    for ax, k in zip(axes.flat, STATE_KEYS, strict=True):
        ax.plot(t, pred["rms"][k], color="tab:blue", label="RMS model - JSBSim")
        ax.plot(t, pred["max"][k], color="tab:blue", linestyle="--", label="max")
        ax.plot(t, pred["plant_vs_log"]["rms"][k], color="tab:gray",
                label="RMS JSBSim re-init - log")
        ax.set_title(k)
        ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("look-ahead, s")
    axes.flat[0].legend(fontsize=7)
    fig.suptitle(f"prediction mismatch over the horizon, {pred['n_starts']} starts, "
                 "logged controls held")
    _save(fig, path, written, "grid")


def plot_response(summary: dict, name: str, states, path: Path, written: list) -> None:
    """Step and doublet of one input: model and plant side by side."""
    r = summary["responses"][name]
    fig, axes = subplots(len(states), 2, figsize=(11, 2.2 * len(states)), sharex=True)
    for col, kind in enumerate(("step", "doublet")):
        d = r[kind]
        for row, s in enumerate(states):
            ax = axes[row, col]
            key = STATE_KEY_OF[s]
            ax.plot(d["t_s"], d["model"][key], label="model", color="tab:blue")
            ax.plot(d["t_s"], d["plant"][key], label="JSBSim", color="tab:red",
                    linestyle="--")
            ax.set_ylabel("d" + key)
            ax.grid(alpha=0.3)
            if row == 0:
                ax.set_title(f"{name} {kind} {d['amplitude']:g} {d['unit']}")
        axes[-1, col].set_xlabel("t, s")
    axes[0, 0].legend(fontsize=7)
    _save(fig, path, written, "column")


def plot_modes(summary: dict, path: Path, written: list) -> None:
    """Named eigenvalues in the complex plane, model vs JSBSim, at each trim."""
    fig, axes = subplots(1, 2, figsize=(12, 5))
    markers = ("o", "s", "^", "v", "D")
    for i, m in enumerate(summary["modes"]):
        mk = markers[i % len(markers)]
        for name in NAMED_MODES:
            row = m[name]
            if row["model"] is None or row["jsbsim"] is None:
                continue
            ax = axes[0] if name in ("short_period", "dutch_roll", "roll") else axes[1]
            for src, color in (("model", "tab:blue"), ("jsbsim", "tab:red")):
                re_, im = row[src]
                ax.scatter([re_, re_], [im, -im], marker=mk, facecolors="none",
                           edgecolors=color)
    for ax, title in zip(axes, ("short period, Dutch roll, roll", "phugoid, spiral"),
                         strict=True):
        ax.axvline(0.0, color="0.5", linewidth=0.8)
        ax.set_xlabel("real, 1/s")
        ax.set_ylabel("imag, rad/s")
        ax.set_title(title)
        ax.grid(alpha=0.3)
    speeds = ", ".join(f"{markers[i % len(markers)]} {m['vt_mps']:g}"
                       for i, m in enumerate(summary["modes"]))
    fig.suptitle(f"modes: blue model, red JSBSim; {speeds} m/s")
    _save(fig, path, written, "wide")


def plot_simplifications(summary: dict, path: Path, written: list) -> None:
    """The cost (score increase) of switching each effect off, per part."""
    simp = summary["simplifications"]
    names = list(simp["options"])
    parts = list(simp["base_score"])
    fig, ax = subplots(figsize=(11, 4.5))
    x = np.arange(len(names))
    w = 0.8 / len(parts)
    for j, p in enumerate(parts):
        vals = [simp["options"][n]["cost"][p] for n in names]
        ax.bar(x + (j - (len(parts) - 1) / 2) * w, np.clip(vals, -5, 50), width=w, label=p)
    ax.set_xticks(x, names)
    ax.axhline(0.0, color="k", linewidth=0.8)
    ax.set_ylabel("score increase with the effect off")
    ax.set_yscale("symlog", linthresh=0.1)
    ax.set_title("share of each simplification (score: error / guard, or / x_typ)")
    ax.legend(fontsize=8)
    _save(fig, path, written)


def plot_all(summary: dict, out_dir) -> list[Path]:
    """Draw every comparison plot into ``out_dir``; returns the files written."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    plot_derivatives(summary, out / "derivatives.png", written)
    plot_prediction(summary, out / "prediction.png", written)
    for name, _, _ in RESPONSE_INPUTS:
        plot_response(summary, name, RESPONSE_STATES[name], out / f"response_{name}.png",
                      written)
    plot_modes(summary, out / "modes.png", written)
    plot_simplifications(summary, out / "simplifications.png", written)
    return written
