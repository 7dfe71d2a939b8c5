"""What the plots draw as a pilot reads it: the heading on the compass, the events.

- The heading (and any course) is drawn wrapped to the compass, 0..360 deg, with the
  line broken where it crosses north (a NaN between the two samples, never a line
  across the axis), on an axis whose ticks are compass headings at multiples of 30, 45
  or 90 deg (:func:`compass_series`, :func:`compass_axis`).  A set point is drawn where
  it resolves: a relative ``"+180"`` is logged as the absolute heading it became, and
  that is what is drawn (no branch chosen from the heading, so no spike).
- Events (``summary.json``'s ``events``) are vertical lines in the style of their kind
  (a fault's start and its end differ in colour and dash), numbered at the top of the
  first axes; the numbers that would touch are stacked in rows
  (:func:`unclash_labels`, run when a figure is laid out), and the legend beside the
  axes lists each number with its time and name (:func:`event_entries`).
- Legends go beside the axes, outside the data (:func:`legend_outside`).
"""

from __future__ import annotations

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.ticker import FixedLocator, FuncFormatter
from matplotlib.transforms import blended_transform_factory

#: colour and dash of each event kind of ``summary.json``'s ``events``
EVENT_STYLES = {"start": ("tab:red", "-."), "end": ("tab:pink", (0, (1, 1.5))),
                "announce": ("tab:purple", "--"), "target": ("tab:green", (0, (5, 2, 1, 2))),
                "estimator": ("tab:orange", ":")}
#: the artists' gid of the event lines and their labels (tests find them)
EVENT_GID = "event"
#: the tick steps of a compass axis, deg, the smallest that keeps at most 7 ticks
COMPASS_STEPS = (30.0, 45.0, 90.0)
#: a jump larger than this between two samples is a wrap at north, deg
WRAP_JUMP_DEG = 180.0


def compass_series(t, psi_deg):
    """A heading wrapped to 0..360 deg with a NaN wherever it crosses north.

    Parameters
    ----------
    t : array
        Times (s) of the samples.
    psi_deg : array
        Heading or course, deg, any branch (NaN where none).

    Returns
    -------
    t_drawn, psi_drawn : ndarray
        The samples wrapped to [0, 360), with one NaN sample inserted between two
        samples that differ by more than 180 deg (at the mean of their times), so no
        line is drawn across the axis.
    """
    t = np.asarray(t, dtype=float)
    psi = np.mod(np.asarray(psi_deg, dtype=float), 360.0)
    if psi.size < 2:
        return t, psi
    with np.errstate(invalid="ignore"):
        jumps = np.flatnonzero(np.abs(np.diff(psi)) > WRAP_JUMP_DEG) + 1
    t_mid = 0.5 * (t[jumps - 1] + t[jumps])
    return np.insert(t, jumps, t_mid), np.insert(psi, jumps, np.nan)


def compass_ticks(lo: float, hi: float) -> np.ndarray:
    """Compass ticks covering ``lo..hi`` deg (within 0..360) at a 30/45/90 deg step.

    Parameters
    ----------
    lo, hi : float
        The range drawn, deg.

    Returns
    -------
    ndarray
        Increasing multiples of the smallest step of :data:`COMPASS_STEPS` that gives
        at most 7 ticks, from the one at or below ``lo`` to the one at or above ``hi``,
        clipped to 0..360; at least two.
    """
    lo, hi = max(0.0, float(lo)), min(360.0, float(hi))
    for step in COMPASS_STEPS:
        a, b = np.floor(lo / step) * step, np.ceil(hi / step) * step
        if b <= a:
            b = a + step
        if (b - a) / step + 1 <= 7 or step == COMPASS_STEPS[-1]:
            break
    ticks = np.arange(a, b + 0.5 * step, step)
    return ticks[(ticks >= 0.0) & (ticks <= 360.0)]


def compass_axis(ax, values) -> None:
    """Scale and tick a heading axis as a compass: 0..360 deg, 30/45/90 deg ticks.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    values : array
        Every heading drawn on the axes (deg, wrapped to 0..360; NaN ignored).
    """
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    lo, hi = (float(v.min()), float(v.max())) if v.size else (0.0, 360.0)
    ticks = compass_ticks(lo, hi)
    pad = 0.03 * (ticks[-1] - ticks[0])   # a line at north (0 or 360) stays in view
    ax.set_ylim(ticks[0] - pad, ticks[-1] + pad)
    ax.yaxis.set_major_locator(FixedLocator(ticks))
    ax.yaxis.set_major_formatter(FuncFormatter(lambda x, _pos: f"{x:03.0f}"))


def _event_name(ev: dict, faults) -> str:
    kind = str(ev.get("kind", ""))
    i = ev.get("fault")
    if isinstance(i, int) and 0 <= i < len(faults) and isinstance(faults[i], dict):
        return f"{faults[i].get('kind', 'fault')} {kind}"
    if kind == "estimator":
        return f"estimator {str(ev.get('what', '')).split(':')[0]}"
    return kind


def _events(summary: dict) -> list:
    """The events of a summary with a time, as (t_s, kind, name)."""
    events = summary.get("events") if isinstance(summary.get("events"), list) else []
    faults = summary.get("faults") if isinstance(summary.get("faults"), list) else []
    return [(float(ev["t_s"]), str(ev.get("kind", "")), _event_name(ev, faults))
            for ev in events
            if isinstance(ev, dict) and isinstance(ev.get("t_s"), (int, float))]


def event_style(kind: str, colour=None) -> dict:
    """The line style of an event of ``kind`` (an overlay's run colour overrides its hue)."""
    c, dash = EVENT_STYLES.get(kind, ("0.3", "-."))
    return {"color": colour or c, "linestyle": dash, "linewidth": 1.0, "alpha": 0.85}


def mark_events(ax, summary: dict, colour=None, labels: bool = False) -> list:
    """Draw the run's events as vertical lines on a time axis.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    summary : dict
        The run's summary (``events``, ``faults``).
    colour : optional
        One colour for every line (an overlay's run colour); default by kind
        (:data:`EVENT_STYLES`).
    labels : bool
        Also number each time with events at the top of the axes (the numbers of
        :func:`event_entries`; events of one step share one).

    Returns
    -------
    list of str
        The kinds drawn, in order of first appearance.
    """
    kinds = []
    for t_s, kind, _ in _events(summary):
        ax.axvline(t_s, gid=EVENT_GID, **event_style(kind, colour))
        if kind not in kinds:
            kinds.append(kind)
    if labels:
        trans = blended_transform_factory(ax.transData, ax.transAxes)
        for k, (t_s, _) in enumerate(_grouped(summary)):
            ax.text(t_s, 0.97, str(k + 1), transform=trans, fontsize=7, color="0.1",
                    ha="center", va="top", gid=EVENT_GID, fontweight="bold")
    return kinds


def _grouped(summary: dict) -> list:
    """[(t_s, [(kind, name), ...])] per time with events, in time order."""
    by_t: dict[float, list] = {}
    for t_s, kind, name in _events(summary):
        if (kind, name) not in by_t.setdefault(t_s, []):
            by_t[t_s].append((kind, name))
    return sorted(by_t.items())


def event_entries(summary: dict) -> list:
    """Legend entries that list the numbered events: ``"2  61.0 s  gps end"``.

    Parameters
    ----------
    summary : dict

    Returns
    -------
    list of matplotlib.lines.Line2D
        One handle per time with events, in the style of its first event.
    """
    out = []
    for k, (t_s, items) in enumerate(_grouped(summary)):
        names = ", ".join(name for _, name in items)
        out.append(Line2D([], [], label=f"{k + 1}  {t_s:.1f} s  {names}",
                          **event_style(items[0][0])))
    return out


def legend_outside(ax, handles=None, fontsize: int = 7):
    """The legend of ``ax`` beside it (right of the axes), never over the data.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    handles : list, optional
        Default the axes' own labelled artists.
    fontsize : int

    Returns
    -------
    matplotlib.legend.Legend or None
        None when there is nothing to list.
    """
    handles = ax.get_legend_handles_labels()[0] if handles is None else handles
    if not handles:
        return None
    return ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0),
                     borderaxespad=0.0, fontsize=fontsize, frameon=False)


def unclash_labels(fig) -> None:
    """Stack the event numbers of each axes in rows so that no two touch.

    Run after the figure's layout (the extents are the renderer's): each number keeps
    its time and takes the highest row where it overlaps no number already placed.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    """
    renderer = fig.canvas.get_renderer()
    for ax in fig.axes:
        texts = sorted((t for t in ax.texts if t.get_gid() == EVENT_GID),
                       key=lambda t: t.get_position()[0])
        if not texts:
            continue
        placed = []
        height = ax.get_window_extent(renderer).height or 1.0
        for text in texts:
            x, _ = text.get_position()
            row_h = (text.get_window_extent(renderer).height + 2.0) / height
            for row in range(40):
                text.set_position((x, 0.97 - row * row_h))
                box = text.get_window_extent(renderer).padded(3.0)
                if not any(box.overlaps(b) for b in placed):
                    break
            placed.append(text.get_window_extent(renderer))
