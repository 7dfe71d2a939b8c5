"""What a pilot reads off the plots must not mislead: the heading on the compass, a
relative set point where it resolves, event labels that do not touch, legends beside
the data, no empty axes and no figure of zeros.

Two real flights (JSBSim, INL-MPC, OSQP): on ideal sensors a 30 deg bank turn from
300 deg through north, then a "+180" reversal, with two faults a second apart (the
solver fails for 1 s at 30 s and again at 31 s: events at 30, 31, 31 and 32 s); and
20 s on the realistic sensors.  Each test reads the figures that
:func:`autopilot.plots.run.run_figures` and :func:`autopilot.plots.overlay.overlay_figures`
build from the logs on disk, laid out as they are saved.
"""

import shutil

import matplotlib.pyplot as plt
import numpy as np
import pytest

from autopilot.flight import fly
from autopilot.mission import load_mission
from autopilot.plots.marks import EVENT_GID, compass_series, compass_ticks
from autopilot.plots.overlay import load_runs, overlay_figures
from autopilot.plots.run import layout_figure, load_run, plot_run, run_figures

TURN = """
mission: reading-turn
sensors: ideal
initial: {h_m: 1000, vt_mps: 45, psi_deg: 300}
legs:
  - name: bank
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 30, h_m: 1000}
    end: {duration_s: 34}
  - name: reverse
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: "+180", h_m: 1000}
    end: {duration_s: 16}
faults:
  - {at_s: 30, kind: solver, for_s: 1}
  - {at_s: 31, kind: solver, for_s: 1}
"""
REALISTIC = """
mission: reading-realistic
sensors: realistic
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: hold
    setpoints: {vt_mps: 45, psi_deg: 20, h_m: 1000}
    end: {duration_s: 20}
"""


def _fly(base, name, text):
    path = base / f"{name}.yaml"
    path.write_text(text)
    result = fly(load_mission(path), base / name, plots=False)
    assert result.status == "complete", result.reason
    return base / name


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    base = tmp_path_factory.mktemp("reading")
    return {"turn": _fly(base, "turn", TURN), "realistic": _fly(base, "realistic", REALISTIC)}


@pytest.fixture(scope="module")
def figures(runs, tmp_path_factory):
    twin = tmp_path_factory.mktemp("twin") / "turn"
    shutil.copytree(runs["turn"], twin)
    figs = {}
    for key, run in runs.items():
        figs.update({(key, n): f for n, f in run_figures(*load_run(run)).items()})
    figs.update({("overlay", n): f
                 for n, f in overlay_figures(load_runs([runs["turn"], twin])).items()})
    for fig in figs.values():
        layout_figure(fig)
    yield figs
    for fig in figs.values():
        plt.close(fig)


def _heading_axes(figs):
    return [ax for fig in figs.values() for ax in fig.axes
            if ax.get_ylabel().startswith("heading")]


def _data_lines(ax):
    """The lines that draw data: not event or leg markers (axvline), not empty."""
    out = []
    for ln in ax.get_lines():
        x, y = np.asarray(ln.get_xdata(), float), np.asarray(ln.get_ydata(), float)
        if ln.get_gid() == EVENT_GID or x.size < 2 or np.all(x == x[0]):
            continue
        if np.count_nonzero(np.isfinite(y)) >= 2:
            out.append(ln)
    return out


def test_the_turn_crosses_north_and_the_reversal_is_relative(runs):
    data, summary = load_run(runs["turn"])
    assert np.max(np.abs(np.diff(data["psi_deg"]))) > 300.0   # 359 -> 0 in the log
    assert np.ptp(data["psi_deg"]) > 300.0
    kinds = [(e["t_s"], e["kind"]) for e in summary["events"]]
    assert kinds == [(30.0, "start"), (31.0, "end"), (31.0, "start"), (32.0, "end")]


def test_heading_ticks_are_compass_headings_in_order(figures):
    axes = _heading_axes(figures)
    assert len(axes) == 3   # attitude.png of both runs, the overlay's attitude
    for ax in axes:
        lo, hi = ax.get_ylim()
        ticks = [float(t.get_text()) for t in ax.get_yticklabels()
                 if t.get_text() and lo <= t.get_position()[1] <= hi]
        assert len(ticks) >= 2, ticks
        assert all(b > a for a, b in zip(ticks, ticks[1:], strict=False)), ticks
        step = ticks[1] - ticks[0]
        assert step in (30.0, 45.0, 90.0), ticks
        assert all(v % step == 0 and 0.0 <= v <= 360.0 for v in ticks), ticks


def test_no_heading_line_jumps_across_the_axis(figures):
    for ax in _heading_axes(figures):
        lines = _data_lines(ax)
        assert lines
        for ln in lines:
            y = np.asarray(ln.get_ydata(), float)
            assert np.nanmin(y) >= 0.0 and np.nanmax(y) < 360.0
            both = np.isfinite(y[1:]) & np.isfinite(y[:-1])
            assert np.max(np.abs(np.diff(y))[both]) <= 180.0, ln.get_label()


def test_the_relative_set_point_is_drawn_where_it_resolved(runs, figures):
    data, _ = load_run(runs["turn"])
    ax = next(a for a in figures[("turn", "attitude.png")].axes
              if a.get_ylabel().startswith("heading"))
    (sp,) = [ln for ln in ax.get_lines() if ln.get_label() == "set point (target flown)"]
    t, y = np.asarray(sp.get_xdata(), float), np.asarray(sp.get_ydata(), float)
    start = np.flatnonzero(data["leg"] == 1)[0]
    target = (data["psi_deg"][start] + 180.0) % 360.0   # "+180" from where the leg began
    drawn = y[(t >= data["t_s"][start]) & np.isfinite(y)]
    assert drawn.size >= 30
    np.testing.assert_allclose(drawn, target, atol=0.5)   # no spike to the far side


def test_event_labels_do_not_touch(figures):
    labelled = 0
    for key, fig in figures.items():
        renderer = fig.canvas.get_renderer()
        for ax in fig.axes:
            boxes = [t.get_window_extent(renderer) for t in ax.texts
                     if t.get_gid() == EVENT_GID]
            labelled += len(boxes)
            for i, a in enumerate(boxes):
                for b in boxes[i + 1:]:
                    assert not a.overlaps(b), (key, ax.get_ylabel())
    assert labelled >= 4 * 3   # 3 times with events in 2 s, on the first axes of 4 figures


def test_a_faults_start_and_end_are_drawn_apart(figures):
    ax = figures[("turn", "altitude_airspeed.png")].axes[0]
    style = {}
    for ln in ax.get_lines():
        if ln.get_gid() == EVENT_GID:
            style.setdefault(float(ln.get_xdata()[0]), (ln.get_color(), ln.get_linestyle()))
    assert style[30.0][0] != style[32.0][0] and style[30.0][1] != style[32.0][1]
    names = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "1  30.0 s  solver start" in names and "3  32.0 s  solver end" in names


def test_legends_stand_beside_the_data(figures):
    seen = 0
    for key, fig in figures.items():
        renderer = fig.canvas.get_renderer()
        for ax in fig.axes:
            legend = ax.get_legend()
            if legend is None:
                continue
            seen += 1
            box, frame = legend.get_window_extent(renderer), ax.get_window_extent(renderer)
            assert box.x0 >= frame.x1, key


def test_no_figure_has_empty_axes(figures):
    for key, fig in figures.items():
        for ax in fig.axes:
            assert _data_lines(ax) or ax.patches, (key, ax.get_ylabel())


def test_no_estimation_figure_on_ideal_sensors(runs, tmp_path):
    written = {p.name for p in plot_run(runs["turn"], tmp_path / "turn")}
    assert "estimation.png" not in written and "attitude.png" in written
    written = {p.name for p in plot_run(runs["realistic"], tmp_path / "realistic")}
    assert "estimation.png" in written


def test_the_overlay_ground_track_draws_the_route(tmp_path):
    run = tmp_path / "square"
    mission = load_mission("missions/routes/square.yaml")
    assert fly(mission, run, plots=False, stop_after_s=20.0).summary["legs"]
    shutil.copytree(run, tmp_path / "twin")
    figs = overlay_figures(load_runs([run, tmp_path / "twin"]))
    try:
        ax = figs["overlay_ground_track.png"].axes[0]
        labels = {ln.get_label() for ln in ax.get_lines()}
        assert "route (tracks)" in labels and "waypoint" in labels
    finally:
        for fig in figs.values():
            plt.close(fig)


@pytest.mark.parametrize("lo, hi, ticks", [
    (0.0, 359.9, [0, 90, 180, 270, 360]), (1.0, 89.0, [0, 30, 60, 90]),
    (89.0, 91.0, [60, 90, 120]), (10.0, 200.0, [0, 45, 90, 135, 180, 225]),
])
def test_compass_ticks(lo, hi, ticks):
    assert list(compass_ticks(lo, hi)) == ticks


def test_compass_series_breaks_at_north():
    t, y = compass_series([0.0, 1.0, 2.0, 3.0], [350.0, 359.0, 361.0, 5.0])
    assert list(t) == [0.0, 1.0, 1.5, 2.0, 3.0]
    assert np.isnan(y[2]) and list(y[[0, 1, 3, 4]]) == [350.0, 359.0, 1.0, 5.0]
