"""``autopilot plot DIR DIR [--out DIR]``: two real runs overlaid on the same axes, each
labelled by mission, controller and the settings that differ; one-line errors."""

import json

import numpy as np
import pytest
from flown import without_progress

from autopilot.apps.cli import main
from autopilot.mission import load_mission
from autopilot.plots.overlay import OVERLAY_FILES, load_runs, overlay_figures, run_labels
from autopilot.record.log import _json_safe

SHORT = """
mission: short
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: climb
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 0, psi_deg: 0, h_m: 1040}
    q: {vt_mps: 10, beta_deg: 10, phi_deg: 10, psi_deg: 10, h_m: 10}
    end: {duration_s: 6}
"""


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory):
    base = tmp_path_factory.mktemp("overlay")
    mission = base / "short.yaml"
    mission.write_text(SHORT)
    lag, paper = base / "lag", base / "paper"
    assert main(["fly", str(mission), "--out", str(lag), "--quiet", "--no-plots"]) == 0
    assert main(["fly", str(mission), "--out", str(paper), "--quiet", "--no-plots",
                 "--set", "engine_lag_s=0"]) == 0
    return base, lag, paper


# the c172p's engine lag is its engine tables' first-order fit (docs/propulsion.md)
LABELS = ["short, inl-mpc, engine_lag_s 1.39", "short, inl-mpc, engine_lag_s 0"]


def test_overlay_writes_the_plots(two_runs, capsys):
    base, lag, paper = two_runs
    out = base / "both"
    assert main(["plot", str(lag), str(paper), "--out", str(out)]) == 0
    printed = capsys.readouterr().out.split()
    assert printed == [str(out / name) for name in OVERLAY_FILES]
    for name in OVERLAY_FILES:
        data = (out / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000
    assert not (lag / "plots").exists() and not (paper / "plots").exists()


def test_every_overlay_labels_both_runs_on_the_same_axes(two_runs):
    _, lag, paper = two_runs
    runs = load_runs([lag, paper])
    assert [r.label for r in runs] == LABELS
    figs = overlay_figures(runs)
    try:
        assert list(figs) == list(OVERLAY_FILES)
        for name, fig in figs.items():
            texts = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
            assert texts[:2] == LABELS, name
        # the altitude axes hold both runs' altitude, in two colours
        ax = figs["overlay_altitude_airspeed.png"].axes[0]
        mine = [ln for ln in ax.get_lines() if ln.get_label() in LABELS]
        assert [ln.get_label() for ln in mine] == LABELS
        for ln, run in zip(mine, runs, strict=True):
            np.testing.assert_array_equal(ln.get_ydata(), run.data["h_m"])
        assert mine[0].get_color() != mine[1].get_color()
        # the runs really differ where the engine lag matters: the airspeed
        vt = [r.data["vt_mps"] for r in runs]
        assert np.max(np.abs(vt[0] - vt[1])) > 0.05
    finally:
        import matplotlib.pyplot as plt

        for fig in figs.values():
            plt.close(fig)


def _summary(path, controller="inl-mpc"):
    m = load_mission(path)
    settings = {k: getattr(m.settings, k) for k in m.settings.field_names()}
    return json.loads(json.dumps(_json_safe({
        "mission": m.name, "settings": settings, "cli": {"controller": controller},
        "initial": vars(m.initial), "status": "complete"})))


def test_labels_name_differing_bounds_controllers_and_seeds(tmp_path):
    from pathlib import Path

    a, b = _summary("missions/heading.yaml"), _summary("missions/heading-bank30.yaml")
    assert run_labels([a, b], [Path("x"), Path("y")]) == [
        "heading, inl-mpc, phi_deg unbounded", "heading-bank30, inl-mpc, phi_deg -30..30"]
    c = _summary("missions/heading.yaml", controller="pid")
    c["status"] = "interrupted"
    assert run_labels([a, c], [Path("x"), Path("y")]) == [
        "heading, inl-mpc", "heading, pid [interrupted]"]
    g1 = _summary("missions/tour-gusty.yaml")
    g2 = _summary("missions/tour-gusty.yaml")
    g2["initial"]["seed"] = 8
    assert run_labels([g1, g2], [Path("x"), Path("y")]) == [
        "tour-gusty, inl-mpc, seed 7", "tour-gusty, inl-mpc, seed 8"]
    assert run_labels([a, dict(a)], [Path("runs/a"), Path("runs/b")]) == [
        "heading, inl-mpc (runs/a)", "heading, inl-mpc (runs/b)"]


def test_single_run_with_out_writes_the_usual_plots_there(two_runs, capsys):
    from autopilot.plots.run import PLOT_FILES

    base, lag, _ = two_runs
    out = base / "single"
    assert main(["plot", str(lag), "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == sorted(PLOT_FILES)
    assert main(["plot", str(lag), "--out", str(out)]) == 2
    assert "already holds" in without_progress(capsys.readouterr().err)


def _error(argv, capsys) -> str:
    assert main(argv) == 2
    cap = capsys.readouterr()
    lines = without_progress(cap.err).splitlines()
    assert len(lines) == 1 and cap.out == "", without_progress(cap.err)
    return lines[0]


def test_overlay_errors_are_one_line_and_write_nothing(two_runs, tmp_path, capsys):
    _, lag, paper = two_runs
    out = tmp_path / "out"
    assert "no-such: no such run directory; allowed: a run directory written by " \
           "'autopilot fly'" in _error(["plot", str(lag), str(tmp_path / "no-such"),
                                        "--out", str(out)], capsys)
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    assert f"{foreign}: has no flight.csv" in _error(
        ["plot", str(lag), str(foreign), "--out", str(out)], capsys)
    assert "given twice" in _error(["plot", str(lag), str(lag), "--out", str(out)], capsys)
    assert not out.exists()
    a_file = tmp_path / "a-file"
    a_file.write_text("x")
    assert "exists and is not a directory" in _error(
        ["plot", str(lag), str(paper), "--out", str(a_file)], capsys)
    assert "cannot create it" in _error(
        ["plot", str(lag), str(paper), "--out", str(a_file / "sub")], capsys)
    assert main(["plot", str(lag), str(paper), "--out", str(out)]) == 0
    capsys.readouterr()
    before = (out / OVERLAY_FILES[0]).read_bytes()
    assert f"--out {out}: already holds {OVERLAY_FILES[0]}" in _error(
        ["plot", str(lag), str(paper), "--out", str(out)], capsys)
    assert (out / OVERLAY_FILES[0]).read_bytes() == before
