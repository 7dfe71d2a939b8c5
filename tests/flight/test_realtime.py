"""``autopilot fly --realtime``: pacing is a floor on wall time that changes nothing in
the flight, late periods are counted, and the FlightGear stream leaves at the paced
rate (received on loopback, timed by the kernel)."""

import csv
import json
import socket
import struct
import threading
import time

import numpy as np
import pytest
from flown import without_progress

from autopilot.apps import cli
from autopilot.flight.pacing import Pacer, chunk_steps, parse_factor

TEN_S = """
mission: ten
initial: {h_m: 1000, vt_mps: 45, psi_deg: 0}
legs:
  - name: climb
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 0, psi_deg: 0, h_m: 1050}
    q: {vt_mps: 10, beta_deg: 10, phi_deg: 10, psi_deg: 10, h_m: 10}
    end: {duration_s: 6}
  - name: turn
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: "+20", h_m: 1050}
    q: {vt_mps: 10, beta_deg: 1, psi_deg: 1, h_m: 10}
    end: {duration_s: 4}
"""

#: JSBSim's FLIGHTGEAR output rate set by JSBSimPlant.enable_flightgear (default 60 Hz)
FG_RATE_HZ = 60.0
#: Linux <asm-generic/socket.h> SO_TIMESTAMP (Python's socket module does not export it)
SO_TIMESTAMP = getattr(socket, "SO_TIMESTAMP", 29)


class _Receiver(threading.Thread):
    """Receives UDP datagrams on loopback with the kernel's arrival time of each."""

    def __init__(self):
        super().__init__(daemon=True)
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 22)
        self.sock.setsockopt(socket.SOL_SOCKET, SO_TIMESTAMP, 1)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.settimeout(0.1)
        self.port = self.sock.getsockname()[1]
        self.stamps, self.sizes = [], []
        self._done = threading.Event()

    def run(self):
        while not self._done.is_set():
            try:
                data, anc, _, _ = self.sock.recvmsg(65536, 256)
            except TimeoutError:
                continue
            stamp = None
            for level, kind, raw in anc:
                if level == socket.SOL_SOCKET and kind == SO_TIMESTAMP:
                    sec, usec = struct.unpack("qq", raw[:16])  # struct timeval
                    stamp = sec + 1e-6 * usec
            assert stamp is not None, "the kernel gave no receive timestamp"
            self.stamps.append(stamp)
            self.sizes.append(len(data))

    def finish(self):
        """Collect what is still queued, then stop; returns the arrival times (s)."""
        n = -1
        while n != len(self.stamps):
            n = len(self.stamps)
            time.sleep(0.3)
        self._done.set()
        self.join()
        self.sock.close()
        return np.array(self.stamps)


def _rows_without_wall_columns(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    wall = [rows[0].index(c) for c in ("ctrl_ms", "est_ms")]  # the wall-time columns
    return [[v for j, v in enumerate(r) if j not in wall] for r in rows]


def _earliest_send_s(n_packets, chunk_steps_max, factor):
    """The earliest wall time, after the first packet, each packet may leave when paced.

    JSBSim sends packet 0 from ``reset`` (before the pacing starts) and packet k >= 1
    at its step 2k - 1 of 1/120 s (60 Hz; measured on this plant). That step lies in
    a chunk that starts no earlier than ``chunk_steps_max`` steps before it, and a
    chunk starts no earlier than its simulated start time / factor.
    """
    k = np.arange(n_packets)
    return np.where(k == 0, 0.0, (2 * k - 1 - chunk_steps_max) / 120.0 / factor)


def test_paced_flight_is_the_same_flight_slower_and_streams_at_the_pace(tmp_path):
    mission = tmp_path / "ten.yaml"
    mission.write_text(TEN_S)
    factor = 4.0
    rx = _Receiver()
    rx.start()
    t0 = time.monotonic()
    rc = cli.main(["fly", str(mission), "--out", str(tmp_path / "paced"), "--quiet",
                   "--no-plots", "--realtime", "4", "--flightgear", f"127.0.0.1:{rx.port}"])
    wall_s = time.monotonic() - t0
    stamps = rx.finish()
    assert rc == 0
    assert cli.main(["fly", str(mission), "--out", str(tmp_path / "free"), "--quiet",
                     "--no-plots"]) == 0

    # a floor on wall time (10 s / 4), never a ceiling; the same flight
    assert wall_s >= 10.0 / factor
    paced = _rows_without_wall_columns(tmp_path / "paced" / "flight.csv")
    free = _rows_without_wall_columns(tmp_path / "free" / "flight.csv")
    assert len(paced) == 21 and paced == free
    s = json.loads((tmp_path / "paced" / "summary.json").read_text())
    rt = s["realtime"]
    assert rt["factor"] == factor and rt["steps"] == 20 and s["cli"]["realtime"] == factor
    assert 0 <= rt["late_steps"] <= rt["steps"] and rt["max_late_ms"] >= 0.0
    assert (rt["late_steps"] == 0) == (rt["max_late_ms"] == 0.0)
    assert s["wall_s"] >= 10.0 / factor
    assert json.loads((tmp_path / "free" / "summary.json").read_text())["realtime"] is None

    # the stream: 60 packets per simulated second, one size, none ahead of its time
    assert stamps.size == 10.0 * FG_RATE_HZ + 1
    assert len(set(rx.sizes)) == 1 and rx.sizes[0] > 100
    chunk = max(chunk_steps(60, 1 / 120, factor))  # JSBSim steps per paced chunk
    assert np.all(_earliest_send_s(stamps.size, chunk, factor) <= stamps - stamps[0])
    assert stamps.size / (stamps[-1] - stamps[0]) <= FG_RATE_HZ * factor * 1.05


def test_flightgear_alone_flies_in_real_time(tmp_path):
    mission = tmp_path / "one.yaml"
    mission.write_text(TEN_S.replace("duration_s: 6", "duration_s: 1").replace(
        "duration_s: 4", "duration_s: 0.5"))
    rx = _Receiver()
    rx.start()
    t0 = time.monotonic()
    assert cli.main(["fly", str(mission), "--out", str(tmp_path / "run"), "--quiet",
                     "--no-plots", "--flightgear", f"127.0.0.1:{rx.port}"]) == 0
    wall_s = time.monotonic() - t0
    stamps = rx.finish()
    s = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert s["realtime"]["factor"] == 1.0 and s["realtime"]["steps"] == 3
    assert wall_s >= 1.5
    assert stamps.size == 1.5 * FG_RATE_HZ + 1
    assert np.all(_earliest_send_s(stamps.size, 2, 1.0) <= stamps - stamps[0])


def test_pace_factor_resolution():
    assert cli.pace_factor(None, None) is None
    assert cli.pace_factor(None, ("localhost", 5550)) == 1.0
    assert cli.pace_factor(8.0, ("localhost", 5550)) == 8.0
    assert cli.pace_factor(0.5, None) == 0.5


@pytest.mark.parametrize("value", ["0", "-2", "nan", "inf", "fast", "1e999"])
def test_bad_factor_is_one_line_exit_2_and_writes_nothing(value, tmp_path, capsys):
    out = tmp_path / "run"
    rc = cli.main(["fly", "missions/climb.yaml", "--out", str(out), "--realtime", value])
    err = without_progress(capsys.readouterr().err).strip().splitlines()
    assert rc == 2 and len(err) == 1, err
    assert f"argument --realtime: '{value}' is not a speed-up factor; allowed: a positive " \
           "finite number" in err[0]
    assert not out.exists()


def test_mission_written_after_a_bare_realtime_gets_a_hint(capsys):
    assert cli.main(["fly", "--realtime", "missions/climb.yaml"]) == 2
    err = without_progress(capsys.readouterr().err)
    assert "'missions/climb.yaml' is not a speed-up factor" in err
    assert "write MISSION before --realtime" in err


def test_parse_factor_accepts_positive_numbers():
    assert parse_factor("4") == 4.0 and parse_factor(0.25) == 0.25
    with pytest.raises(ValueError):
        parse_factor(None)


def test_chunks_cover_the_period_one_display_frame_each():
    assert chunk_steps(60, 1 / 120, 1.0) == [2] * 30  # 1/60 s of flight per frame
    four = chunk_steps(60, 1 / 120, 4.0)
    assert sum(four) == 60 and len(four) == 8 and set(four) == {7, 8}
    assert chunk_steps(60, 1 / 120, 100.0) == [60]  # faster than a frame: one chunk
    assert chunk_steps(60, 1 / 120, 0.1) == [1] * 60  # slow motion: every step


class _Clock:
    """A wall clock that moves only when told (the test's 'controller time') or slept."""

    def __init__(self):
        self.t = 0.0
        self.sleeps = 0

    def __call__(self):
        return self.t

    def sleep(self, seconds):
        self.sleeps += 1
        self.t += seconds


def test_late_periods_are_counted_and_not_made_up():
    """Periods of dT / 4 = 125 ms on JSBSim: work of 200 and 300 ms overruns by 75 and
    175 ms; after an overrun the schedule restarts there (no faster period follows)."""
    from autopilot.plant import JSBSimPlant

    plant = JSBSimPlant()
    plant.reset(h_m=1000.0, vt_mps=45.0)
    t_sim0 = plant.t_s
    clock = _Clock()
    pacer = Pacer(4.0, clock=clock, sleep=clock.sleep)
    pacer.start()
    ends = []
    for work_s in (0.01, 0.2, 0.01, 0.01, 0.3, 0.01):
        clock.t += work_s  # the controller's step
        pacer.advance(plant, 0.5)
        ends.append(clock.t)
    np.testing.assert_allclose(ends, [0.125, 0.325, 0.45, 0.575, 0.875, 1.0], atol=1e-12)
    assert plant.t_s - t_sim0 == pytest.approx(3.0)
    assert pacer.report() == {"factor": 4.0, "steps": 6, "late_steps": 2,
                              "max_late_ms": pytest.approx(175.0)}
    # 8 chunks a period; the late periods had no time left for any sleep
    assert clock.sleeps == 4 * 8
    assert Pacer(None).report() is None
