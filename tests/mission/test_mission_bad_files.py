"""Broken mission files: each gets one line naming file, key path and what is allowed,
exit code 2 and no traceback, through the real CLI."""

import subprocess
import sys
from pathlib import Path

import pytest
from flown import assert_refused, without_progress

from autopilot.apps.cli import main

BAD_DIR = Path(__file__).parent.parent / "bad_missions"
BAD_FILES = sorted(BAD_DIR.glob("*.yaml"))


def test_there_are_at_least_twenty_broken_files():
    assert len(BAD_FILES) >= 20


@pytest.mark.parametrize("path", BAD_FILES, ids=[p.stem for p in BAD_FILES])
def test_bad_file_gives_one_line_and_exit_2(path, capsys, tmp_path):
    out_dir = tmp_path / "run"
    rc = main(["fly", str(path), "--out", str(out_dir), "--quiet"])
    assert_refused(rc, capsys, path, out_dir)


def test_python_tag_constructs_nothing(tmp_path, capsys):
    marker = Path("/tmp/autopilot-pwned")
    marker.unlink(missing_ok=True)
    assert main(["fly", str(BAD_DIR / "python_tag.yaml"), "--quiet"]) == 2
    assert not marker.exists()


def _generated_cases(tmp_path):
    binary = tmp_path / "binary.yaml"
    binary.write_bytes(b"mission: x\ninitial: \xff\xfe\x00\x81\n")
    directory = tmp_path / "a_directory.yaml"
    directory.mkdir()
    return [
        (binary, "byte 20 is not UTF-8; allowed: a UTF-8 text file"),
        (directory, "is a directory; allowed: a mission YAML file"),
        (tmp_path / "missing.yaml", "no such file; allowed: a mission YAML file"),
    ]


def test_unreadable_inputs_exit_2(tmp_path, capsys):
    for path, expected in _generated_cases(tmp_path):
        rc = main(["fly", str(path), "--quiet"])
        err = without_progress(capsys.readouterr().err).strip().splitlines()
        assert rc == 2
        assert len(err) == 1 and f"{path}: {expected}" in err[0], err


def test_console_script_prints_no_traceback(tmp_path):
    """The installed entry point: stderr is exactly one line (after what a cold cache
    announces), exit code 2."""
    exe = Path(sys.executable).with_name("autopilot")
    proc = subprocess.run([str(exe), "fly", str(BAD_DIR / "h_setpoint_too_high.yaml")],
                          capture_output=True, text=True, timeout=60, cwd=tmp_path)
    assert proc.returncode == 2
    err = without_progress(proc.stderr)
    assert err.count("\n") == 1 and "Traceback" not in proc.stderr
    assert "legs[1].setpoints.h_m: 7000 m is above the c172p's ceiling 6000 m" in err
    assert not (tmp_path / "runs").exists()


@pytest.mark.parametrize("argv, expected", [
    (["fly"], "the following arguments are required: MISSION"),
    (["fly", "missions/climb.yaml", "--seed", "x"], "argument --seed: invalid int value"),
    (["fly", "missions/climb.yaml", "--seed", "-3"], "--seed -3: allowed an integer"),
    (["fly", "missions/climb.yaml", "--flightgear", "host:99999"], "port 99999 out of range"),
    (["fly", "missions/climb.yaml", "--flightgear", "a b:c"], "allowed HOST:PORT"),
    (["frobnicate"], "invalid choice: 'frobnicate'"),
    (["plot", "/nonexistent/run"], "no such run directory"),
])
def test_cli_usage_errors_exit_2(argv, expected, capsys):
    rc = main(argv)
    err = without_progress(capsys.readouterr().err).strip().splitlines()
    assert rc == 2
    assert len(err) == 1 and expected in err[0], err
