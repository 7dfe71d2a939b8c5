"""``autopilot fly`` / ``autopilot plot`` end to end: output, exit codes, run directories,
JSBSim's own CSV log and the FlightGear UDP stream."""

import json
import socket

import numpy as np
import pytest
from flown import without_progress

from autopilot import flight
from autopilot.apps import cli
from autopilot.core.contracts import Controller, StepDiagnostics
from autopilot.plots.run import PLOT_FILES
from autopilot.record.log import read_log

TINY = """
mission: tiny
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: hold
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 0, psi_deg: 0, h_m: 1000}
    q: {vt_mps: 10, beta_deg: 10, phi_deg: 10, psi_deg: 10, h_m: 10}
    end: {duration_s: 3}
"""

LOW = """
mission: low
initial: {h_m: 150, vt_mps: 45, psi_deg: 0}
legs:
  - name: low-hold
    setpoints: {vt_mps: 45, h_m: 150}
    q: {vt_mps: 10, h_m: 10}
    end: {duration_s: 120}
"""


@pytest.fixture
def tiny(tmp_path):
    p = tmp_path / "tiny.yaml"
    p.write_text(TINY)
    return p


def test_fly_writes_run_dir_and_prints_table(tiny, tmp_path, capsys):
    run = tmp_path / "run"
    rc = cli.main(["fly", str(tiny), "--out", str(run), "--no-plots"])
    cap = capsys.readouterr()
    assert rc == 0
    # not a terminal: no progress bar (a cold cache's one-line compile notice, and the
    # plain progress lines of a flight slower than their interval, only)
    assert [ln for ln in without_progress(cap.err).splitlines() if "compiling" not in ln
            and not ln.startswith("autopilot: [")] == [], without_progress(cap.err)
    assert "\r" not in without_progress(cap.err)
    lines = cap.out.splitlines()
    assert lines[0].startswith("  leg ") and "ended by" in lines[0]   # a ! column first
    assert lines[2].startswith("  hold ") and "duration" in lines[2]   # flown as asked
    assert "tiny: complete" in cap.out
    assert read_log(run / "flight.csv")["t_s"].size == 6
    assert not (run / "plots").exists()
    s = json.loads((run / "summary.json").read_text())
    assert s["cli"]["mission"] == str(tiny) and s["status"] == "complete"


def test_quiet_prints_nothing_and_default_out_is_runs(tiny, tmp_path, capsys,
                                                      monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert cli.main(["fly", str(tiny), "--quiet", "--no-plots"]) == 0
    cap = capsys.readouterr()
    assert cap.out == "" and without_progress(cap.err) == ""
    (run,) = (tmp_path / "runs").iterdir()
    assert run.name.startswith("tiny-") and (run / "flight.csv").is_file()


def test_out_dir_holding_a_flight_is_refused_and_kept(tiny, tmp_path, capsys):
    run = tmp_path / "run"
    assert cli.main(["fly", str(tiny), "--out", str(run), "--quiet", "--no-plots"]) == 0
    before = (run / "flight.csv").read_bytes()
    rc = cli.main(["fly", str(tiny), "--out", str(run), "--quiet"])
    err = without_progress(capsys.readouterr().err).strip().splitlines()
    assert rc == 2 and len(err) == 1 and "already holds a flight" in err[0]
    assert (run / "flight.csv").read_bytes() == before


def test_progress_bar_only_on_a_terminal():
    import io

    class Tty(io.StringIO):
        def isatty(self):
            return True

    stream = Tty()
    bar = cli.ProgressBar(stream, width=10)
    bar(0.0, 100.0, 0, "climb")
    bar(50.0, 100.0, 0, "climb")
    bar.finish()
    text = stream.getvalue()
    assert "[..........] t =    0.0 s  leg 1: climb" in text
    assert "[#####.....] t =   50.0 s" in text and text.endswith("\n")
    # A mission whose legs settle early ends complete: the bar is filled at the end.
    stream = Tty()
    bar = cli.ProgressBar(stream, width=10)
    bar(0.0, 570.0, 0, "climb")
    bar(158.5, 570.0, 3, "level-off")
    bar.finish(complete=True)
    assert stream.getvalue().rstrip("\n").endswith("[##########] t =  158.5 s  leg 4: "
                                                    "level-off           ")


def test_progress_bar_follows_the_legs():
    """Three legs of at most 100 s each; the first ends on settling at 20 s.  The bar
    moves to the second leg's start (a third), then along it: not 20/300 then 70/300
    of the mission's maximum, which jumped to the end when the legs ended early."""
    import io

    class Tty(io.StringIO):
        def isatty(self):
            return True

    stream = Tty()
    bar = cli.ProgressBar(stream, width=30, legs_s=[100.0, 100.0, 100.0])
    bar(0.0, 300.0, 0, "climb")
    assert bar.fraction(10.0, 300.0, 0) == pytest.approx(10.0 / 300.0)
    bar(20.0, 300.0, 1, "turn")       # leg 1 ended early, on settling
    assert "[##########....................] t =   20.0 s  leg 2/3: turn" in stream.getvalue()
    assert bar.fraction(70.0, 300.0, 1) == pytest.approx(150.0 / 300.0)
    bar(70.0, 300.0, 1, "turn")
    assert "[###############...............] t =   70.0 s  leg 2/3" in stream.getvalue()
    assert bar.fraction(250.0, 300.0, 1) == pytest.approx(200.0 / 300.0)  # at most its share
    bar(90.0, 300.0, 2, "level")
    assert bar.fraction(95.0, 300.0, 2) == pytest.approx(205.0 / 300.0)
    bar.finish(complete=True)
    assert stream.getvalue().rstrip("\n").endswith("[" + "#" * 30 + "] t =   90.0 s  leg "
                                                    "3/3: level               ")


class _Dive(Controller):
    """Test-only controller: throttle idle, elevator full nose-down (to hit the ground)."""

    def step(self, x, u_prev, target):
        u = np.array([0.0, 20.0, 0.0, 0.0])
        return u, StepDiagnostics(iterations=1, qp_status="solved")


def test_plant_health_end_exits_3_and_keeps_log(tmp_path, capsys, monkeypatch):
    p = tmp_path / "low.yaml"
    p.write_text(LOW)
    monkeypatch.setattr(flight, "make_controller", lambda settings, *aircraft: _Dive())
    run = tmp_path / "run"
    rc = cli.main(["fly", str(p), "--out", str(run)])
    cap = capsys.readouterr()
    assert rc == 3
    assert "flight ended early: plant health: ground" in without_progress(cap.err)
    s = json.loads((run / "summary.json").read_text())
    assert s["status"] == "plant_health" and s["complete"] is False
    assert "ground" in s["reason"]
    assert s["legs"][0]["ended_by"] == "plant_health"
    log = read_log(run / "flight.csv")
    assert 2 <= log["t_s"].size < 240 and log["h_m"][-1] < 60.0
    assert len(list((run / "plots").glob("*.png"))) == len(PLOT_FILES)


def test_plant_log_writes_jsbsim_csv_at_full_rate(tiny, tmp_path):
    run = tmp_path / "run"
    assert cli.main(["fly", str(tiny), "--out", str(run), "--quiet", "--no-plots",
                     "--plant-log"]) == 0
    lines = (run / "plant.csv").read_text().splitlines()
    # 3 s at 120 Hz (plus the header and JSBSim's first sample)
    assert 340 <= len(lines) - 1 <= 370, len(lines)


def test_plant_log_into_a_run_dir_named_relative_to_the_working_dir(tiny, tmp_path,
                                                                    monkeypatch):
    # JSBSim reads a relative directive path from its own root, not the working dir
    monkeypatch.chdir(tmp_path)
    assert cli.main(["fly", "tiny.yaml", "--out", "run", "--quiet", "--no-plots",
                     "--plant-log"]) == 0
    assert 340 <= len((tmp_path / "run" / "plant.csv").read_text().splitlines()) - 1 <= 370


def test_flightgear_stream_reaches_loopback(tiny, tmp_path):
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind(("127.0.0.1", 0))
    sock.settimeout(2.0)
    port = sock.getsockname()[1]
    try:
        # --flightgear alone paces to real time (tests/flight/test_realtime.py); 30x keeps it short
        assert cli.main(["fly", str(tiny), "--out", str(tmp_path / "run"), "--quiet",
                         "--no-plots", "--flightgear", f"127.0.0.1:{port}",
                         "--realtime", "30"]) == 0
        packets = []
        try:
            while len(packets) < 50:
                packets.append(sock.recv(65536))
        except TimeoutError:
            pass
    finally:
        sock.close()
    assert len(packets) >= 50
    assert len({len(pk) for pk in packets}) == 1 and len(packets[0]) > 100


def test_parse_hostport_defaults():
    assert cli.parse_hostport("localhost:5550") == ("localhost", 5550)
    assert cli.parse_hostport(":6000") == ("localhost", 6000)
    assert cli.parse_hostport("10.0.0.2") == ("10.0.0.2", 5550)


def test_subcommands_register_once():
    assert {"fly", "plot"} <= set(cli.COMMANDS)
    with pytest.raises(ValueError):
        cli.register("fly", "again", lambda p: None, lambda a: 0)


@pytest.mark.parametrize("name", ["pid", "lmpc", "jsbsim-ap"])
def test_fly_with_a_named_baseline_controller(tiny, tmp_path, name, capsys):
    """``autopilot fly --controller NAME`` flies the mission with that controller."""
    out = tmp_path / f"run-{name}"
    assert cli.main(["fly", str(tiny), "--out", str(out), "--no-plots", "--quiet",
                     "--controller", name]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["cli"]["controller"] == name
    log = read_log(out / "flight.csv")
    assert len(log["t_s"]) == 6  # 3 s at dT = 0.5 s
    assert np.all(np.isfinite(log["h_m"]))
    assert np.abs(log["h_m"] - 1000.0).max() < 5.0


def test_fly_with_an_unknown_controller_is_a_user_error(tiny, tmp_path, capsys):
    out = tmp_path / "never"
    assert cli.main(["fly", str(tiny), "--out", str(out), "--controller", "autoland"]) == 2
    err = without_progress(capsys.readouterr().err).strip()
    assert err.count("\n") == 0 and "--controller 'autoland'" in err and "pid" in err
    assert not out.exists()
