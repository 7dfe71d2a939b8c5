"""Inputs found by review that used to raise a traceback, hang or overwrite a log:
each is now one line on stderr and exit code 2, with nothing written."""

import os
from pathlib import Path

import pytest
from flown import without_progress

from autopilot.apps import cli

MISSIONS = Path(__file__).resolve().parents[2] / "missions"
CLIMB = (MISSIONS / "climb.yaml").read_text()


def _run(argv, capsys):
    code = cli.main(argv)
    err = without_progress(capsys.readouterr().err).strip()
    return code, err


def test_a_fifo_is_refused_without_blocking(tmp_path, capsys):
    fifo = tmp_path / "mission.yaml"
    os.mkfifo(fifo)
    code, err = _run(["fly", str(fifo)], capsys)
    assert code == 2 and "is not a regular file" in err and "\n" not in err


@pytest.mark.parametrize("text, expect", [
    (CLIMB.replace("duration_s: 300", "duration_s: " + "9" * 400), "is too large"),
    (CLIMB.replace("controller: {dt_s: 0.5,", "controller: {dt_s: 0.01,"),
     "controller.dt_s: 0.01 s; allowed: a whole number of JSBSim steps"),
    (CLIMB.replace("hp: 20,", "hp: .inf,"), "controller.hp: is the number inf"),
    (CLIMB.replace("hp: 20, hc: 17", "hp: 1000, hc: 17"), "controller.hp: 1000; allowed"),
])
def test_numbers_that_used_to_raise(tmp_path, capsys, text, expect):
    path = tmp_path / "m.yaml"
    path.write_text(text)
    out = tmp_path / "never"
    code, err = _run(["fly", str(path), "--out", str(out)], capsys)
    assert code == 2 and expect in err and "\n" not in err, err
    assert not out.exists()


def test_out_under_a_file_is_a_one_line_error(tmp_path, capsys):
    (tmp_path / "afile").write_text("x")
    code, err = _run(["fly", str(MISSIONS / "climb.yaml"), "--out",
                      str(tmp_path / "afile" / "sub")], capsys)
    assert code == 2 and "cannot create it" in err and "\n" not in err


def test_duel_refuses_to_overwrite_an_interrupted_duels_flights(tmp_path, capsys):
    out = tmp_path / "duel"
    (out / "pid").mkdir(parents=True)
    (out / "pid" / "flight.csv").write_text("precious")
    code, err = _run(["duel", str(MISSIONS / "climb.yaml"), "--controllers", "pid",
                      "--out", str(out)], capsys)
    assert code == 2 and "already holds a flight" in err
    assert (out / "pid" / "flight.csv").read_text() == "precious"


def test_plot_of_a_foreign_csv_names_the_missing_columns(tmp_path, capsys):
    run = tmp_path / "run"
    run.mkdir()
    (run / "flight.csv").write_text("t_s,leg,vt_mps\n0,0,45\n0.5,0,45\n")
    (run / "summary.json").write_text("[1, 2]")
    code, err = _run(["plot", str(run)], capsys)
    assert code == 2 and "missing columns" in err and "h_m" in err and "\n" not in err
