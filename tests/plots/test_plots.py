"""Plots and the leg table that read right, on a real short flight.

One flight (JSBSim, INL-MPC, OSQP, ~24 s of mission time) turns left across north,
then holds its heading while the engine fails at 18 s: the controller is told at 19 s
and glides (vt 42 m/s, wings level, heading held, altitude free).  Every test reads
the figures :func:`autopilot.plots.run.run_figures` builds from the log on disk, or the
summary and table written from it; each asserts something they once got wrong.
"""

import json
import shutil

import matplotlib.pyplot as plt
import numpy as np
import pytest

from autopilot.analysis.settling import SETTLE_BAND, SETTLE_FOR_S, settled_from
from autopilot.apps.cli import results_table
from autopilot.core.states import wrap_180
from autopilot.flight import fly
from autopilot.mission import load_mission
from autopilot.mission.targets import BEST_GLIDE_VT_MPS
from autopilot.plots.marks import EVENT_GID
from autopilot.plots.overlay import load_runs, overlay_figures
from autopilot.plots.run import CAPTION_GID, PLOT_FILES, load_run, run_figures
from autopilot.record.log import read_log

ACROSS_NORTH = """
mission: plots-north
initial: {h_m: 1200, vt_mps: 45, psi_deg: 10}
legs:
  - name: turn-left
    setpoints: {vt_mps: 45, psi_deg: "-30", h_m: 1200}
    end: {duration_s: 16}
  - name: hold
    setpoints: {vt_mps: 45, psi_deg: 340, h_m: 1200}
    end: {duration_s: 8}
faults:
  - {at_s: 18, kind: engine}
"""
FAULT_S, TOLD_S = 18.0, 19.0


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    base = tmp_path_factory.mktemp("plots")
    path = base / "north.yaml"
    path.write_text(ACROSS_NORTH)
    result = fly(load_mission(path), base / "run")
    assert result.status == "complete", result.reason
    return base / "run"


@pytest.fixture
def figures(run):
    data, summary = load_run(run)
    figs = run_figures(data, summary)
    yield data, summary, figs
    for fig in figs.values():
        plt.close(fig)


def _time_axes(figs):
    return [ax for name, fig in figs.items() if name != "ground_track.png" for ax in fig.axes]


def _line(ax, label):
    (line,) = [ln for ln in ax.get_lines() if ln.get_label() == label]
    return line


def test_the_flight_crosses_north_and_the_log_wraps(figures):
    data, summary, _ = figures
    assert np.max(np.abs(np.diff(data["psi_deg"]))) > 300.0  # 0.x -> 359.x in the log
    assert [e["t_s"] for e in summary["events"]] == [FAULT_S, TOLD_S, TOLD_S]


def test_heading_is_drawn_without_a_jump_over_180_deg(figures):
    data, _, figs = figures
    ax = figs["attitude.png"].axes[2]
    psi = _line(ax, "heading psi [deg]").get_ydata()
    assert np.nanmax(np.abs(np.diff(psi))) < 10.0  # 0.5 s steps at a few deg/s
    assert np.count_nonzero(np.isnan(psi)) == 1     # broken once, where it crosses north
    np.testing.assert_allclose(psi[np.isfinite(psi)], data["psi_deg"], atol=1e-9)
    sp = _line(ax, "set point (target flown)").get_ydata()
    assert np.nanmax(np.abs(sp - 340.0)) < 1.0      # "-30" from 10 resolved: 340, no spike
    # the tick labels are compass headings
    labels = [t.get_text() for t in ax.get_yticklabels()]
    assert all(0.0 <= float(t) <= 360.0 for t in labels if t)


def test_the_fault_is_marked_on_every_time_axis(figures):
    _, _, figs = figures
    axes = _time_axes(figs)
    assert len(axes) == 2 + 4 + 4 + (2 + 2) + 3   # mpc.png: + the disturbances
    for ax in axes:
        xs = {float(ln.get_xdata()[0]) for ln in ax.get_lines() if ln.get_gid() == EVENT_GID}
        assert {FAULT_S, TOLD_S} <= xs, ax.get_ylabel()
    # named once per figure, the events of one step together
    first = figs["altitude_airspeed.png"].axes[0]
    texts = [t.get_text() for t in first.texts if t.get_gid() == EVENT_GID]
    assert texts == ["1", "2"]
    listed = [t.get_text() for t in first.get_legend().get_texts()]
    assert listed[-2:] == ["1  18.0 s  engine start",
                           "2  19.0 s  engine announce, engine target"]
    track = figs["ground_track.png"].axes[0]
    assert sum(ln.get_gid() == EVENT_GID for ln in track.get_lines()) == 3


def test_set_points_drawn_are_the_target_flown(figures):
    data, _, figs = figures
    t = data["t_s"]
    ax_h, ax_vt = figs["altitude_airspeed.png"].axes
    h_sp = _line(ax_h, "set point (target flown)").get_ydata()
    assert np.all(h_sp[t < TOLD_S] == 1200.0)
    assert np.all(np.isnan(h_sp[t >= TOLD_S]))  # the glide leaves the altitude free
    vt_sp = _line(ax_vt, "set point (target flown)").get_ydata()
    assert np.all(vt_sp[t < TOLD_S] == 45.0)
    assert np.all(vt_sp[t >= TOLD_S] == BEST_GLIDE_VT_MPS)


def test_step_time_axis_is_scaled_to_the_step_times(figures):
    data, _, figs = figures
    ax = figs["mpc.png"].axes[0]
    top = ax.get_ylim()[1]
    ms = np.max(data["ctrl_ms"])
    assert ms <= top <= 2.0 * ms  # not the 500 ms control period
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "control period 500 ms (off the scale)" in texts


def test_iteration_ticks_are_whole_numbers(figures):
    _, _, figs = figures
    ax = figs["mpc.png"].axes[1]
    lo, hi = ax.get_ylim()
    ticks = [v for v in ax.get_yticks() if lo <= v <= hi]
    assert len(ticks) >= 2 and all(float(v).is_integer() for v in ticks), ticks


def test_every_figure_has_a_caption_with_mission_and_aircraft(figures, run):
    data, summary, figs = figures
    assert list(figs) == list(PLOT_FILES)
    for name, fig in figs.items():
        (caption,) = [t.get_text() for t in fig.texts if t.get_gid() == CAPTION_GID]
        assert caption == f"mission plots-north ({run.parent / 'north.yaml'}); aircraft " \
                          "c172p", name
    other = run_figures(data, dict(summary, aircraft="x8"))
    try:
        (caption,) = [t.get_text() for t in other["mpc.png"].texts
                      if t.get_gid() == CAPTION_GID]
        assert caption.endswith("aircraft x8")
    finally:
        for fig in other.values():
            plt.close(fig)


def test_overlay_reads_right_too(run, tmp_path):
    twin = tmp_path / "twin"
    shutil.copytree(run, twin)
    figs = overlay_figures(load_runs([run, twin]))
    try:
        ax = figs["overlay_attitude.png"].axes[2]
        for line in ax.get_lines()[:1]:
            assert np.nanmax(np.abs(np.diff(line.get_ydata()))) < 10.0
        for name, fig in figs.items():
            if name == "overlay_ground_track.png":
                continue
            for a in fig.axes:
                xs = {float(ln.get_xdata()[0]) for ln in a.get_lines()
                      if ln.get_gid() == EVENT_GID}
                assert FAULT_S in xs, (name, a.get_ylabel())
        ms = figs["overlay_mpc.png"].axes[0]
        data, _ = load_run(run)
        assert ms.get_ylim()[1] <= 2.0 * np.max(data["ctrl_ms"])
        it = figs["overlay_mpc.png"].axes[1]
        assert all(float(v).is_integer() for v in it.get_yticks())
        (caption,) = [t.get_text() for t in figs["overlay_mpc.png"].texts
                      if t.get_gid() == CAPTION_GID]
        assert caption.startswith("mission plots-north (") and caption.endswith("c172p")
    finally:
        for fig in figs.values():
            plt.close(fig)


def test_the_leg_after_the_fault_is_scored_against_the_glide(run):
    s = json.loads((run / "summary.json").read_text())
    turn, hold = s["legs"]
    assert turn["target"] == "leg" and turn["scored_from_s"] == 0.0
    assert hold["target"] == "leg, then glide from 19 s"
    assert hold["scored_from_s"] == TOLD_S and hold["left_free"] == {"h_m": TOLD_S}
    assert "h_m" not in hold["states"]
    vt = hold["states"]["vt_mps"]
    assert vt["setpoint"] == BEST_GLIDE_VT_MPS and vt["stepped"] is True
    log = read_log(run / "flight.csv")
    told = np.flatnonzero(log["t_s"] == TOLD_S)[0]
    assert vt["initial_error"] == pytest.approx(log["vt_mps"][told] - BEST_GLIDE_VT_MPS)
    assert vt["initial_error"] > 2.0  # 45 -> 42 m/s, less what 1 s without thrust lost
    assert hold["states"]["psi_deg"]["setpoint"] == pytest.approx(
        s["glide"]["psi_deg"] % 360.0)
    line = next(ln for ln in results_table(s).splitlines() if ln.startswith("  hold "))
    assert "h_m free from 19 s" in line and "[leg, then glide from 19 s]" in line
    assert "vt_mps os " in line


def test_a_turn_that_settles_late_in_its_leg_is_not_settled(run):
    """The turn leg (16 s) turns for its first 8 s and is inside the 1 deg band for
    the last 8 s only, less than the 10 s dwell: "not settled", where the mean of the
    leg's last 20 s (what the table once gave) was the turn itself."""
    s = json.loads((run / "summary.json").read_text())
    log = read_log(run / "flight.csv")
    turn = s["legs"][0]
    psi = turn["states"]["psi_deg"]
    rows = log["leg"] == 0
    t = log["t_s"][rows]
    err = wrap_180(log["psi_deg"][rows] - log["psi_sp_deg"][rows])
    in_band_s = turn["t_end_s"] - settled_from(t, err, psi["band"])
    assert psi["band"] == SETTLE_BAND["psi"] == 1.0
    assert 0.0 < in_band_s < SETTLE_FOR_S
    assert np.mean(err[t >= t[-1] - 20.0]) > 5.0  # the old "steady error"
    assert psi["steady_state_error"] is None and psi["settled_at_s"] is None
    assert psi["overshoot"] == pytest.approx(np.max(-err), abs=1e-6)  # past 340 to the left
    line = next(ln for ln in results_table(s).splitlines() if ln.startswith("  turn-left"))
    assert f"psi_deg os {psi['overshoot']:.2f} not settled" in line
    # the states it held all along settled at once: their steady error is their mean
    h = turn["states"]["h_m"]
    assert h["settled_at_s"] == 0.0
    assert h["steady_state_error"] == pytest.approx(np.mean(log["h_m"][rows] - 1200.0))
    assert f"h_m dev {h['max_abs_dev']:.2f} ss {h['steady_state_error']:+.2f}" in line
