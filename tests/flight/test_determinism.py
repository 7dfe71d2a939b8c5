"""Same mission, same seed, two processes: the same flight, row for row.

Each flight is a separate ``autopilot fly`` process (the installed console script), so
nothing is shared but the files: JSBSim, its turbulence generator, the model and OSQP
all start from scratch. ``flight.csv`` must be identical apart from ``ctrl_ms`` and ``est_ms``, the
controller's wall time. A third flight with another seed must differ, so the
turbulence is really on and the comparison can fail; a fourth with the same
turbulence but another sensor seed (``sensors: {seed: N}``) too: the flight flies on
its realistic sensors (the default), and their noise comes from the seed alone.
"""

import csv
import subprocess
import sys
from pathlib import Path

import pytest

from autopilot.record.columns import TIMING_COLUMNS

#: 36 s in wind and severity-3 turbulence: a climb and a heading change, enough for
#: every part of the loop (set-point switch, settling checks, bounds) to run
MISSION = """\
mission: determinism
initial:
  h_m: 1000
  vt_mps: 45
  psi_deg: 30
  wind_ned_mps: [-4, 3, 0]
  turbulence: {severity: 3, seed: 11}
legs:
  - name: climb
    setpoints: {vt_mps: 45, beta_deg: 0, phi_deg: 0, psi_deg: 30, h_m: 1040}
    q: {vt_mps: 10, beta_deg: 10, phi_deg: 10, psi_deg: 10, h_m: 10}
    end: {duration_s: 18}
  - name: turn
    setpoints: {vt_mps: 45, beta_deg: 0, psi_deg: "+45", h_m: 1040}
    q: {vt_mps: 10, beta_deg: 1, psi_deg: 1, h_m: 10}
    end:
      duration_s: 18
      settled: {tolerances: {psi_deg: 3}, for_s: 5}
"""
WALL_TIME_COLUMNS = TIMING_COLUMNS


def _fly(mission: Path, out: Path, *seed_args) -> subprocess.Popen:
    exe = Path(sys.executable).with_name("autopilot")
    return subprocess.Popen([str(exe), "fly", str(mission), "--out", str(out), "--quiet",
                             "--no-plots", *seed_args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, cwd=out.parent)


def _rows(run: Path):
    with open(run / "flight.csv", newline="") as f:
        reader = csv.DictReader(f)
        return [{k: v for k, v in row.items() if k not in WALL_TIME_COLUMNS}
                for row in reader]


@pytest.mark.slow
def test_same_seed_in_two_processes_flies_the_same_flight(tmp_path):
    mission = tmp_path / "determinism.yaml"
    mission.write_text(MISSION)
    noise = tmp_path / "other-noise.yaml"
    noise.write_text(MISSION + "sensors: {seed: 3}\n")
    runs = {name: tmp_path / name for name in ("first", "second", "other_seed", "noise")}
    procs = [_fly(mission, runs["first"]), _fly(mission, runs["second"])]
    procs.append(_fly(mission, runs["other_seed"], "--seed", "12"))
    for p in procs:
        out, err = p.communicate(timeout=300)
        assert p.returncode == 0, err
    p = _fly(noise, runs["noise"])
    assert p.communicate(timeout=300) and p.returncode == 0

    first, second, other = (_rows(runs[n]) for n in ("first", "second", "other_seed"))
    assert len(first) == 72  # 36 s at dT 0.5 s: rows at t = 0, 0.5, .., 35.5
    assert first[0].keys() >= {"t_s", "h_m", "psi_deg", "thtl", "de_deg", "qp_status"}
    for i, (a, b) in enumerate(zip(first, second, strict=True)):
        assert a == b, f"row {i} differs: " + ", ".join(
            f"{k} {a[k]} vs {b[k]}" for k in a if a[k] != b[k])
    # another seed: other gusts, another flight (the states, not only the controls)
    assert len(other) == len(first)
    differs = [i for i, (a, b) in enumerate(zip(first, other, strict=True)) if a["h_m"] != b["h_m"]]
    assert len(differs) > len(first) // 2
    # the sensors are in the loop: their estimate is logged, and other noise (same
    # gusts) is another flight
    assert first[0]["est_h_m"] != "" and first[5]["est_h_m"] != first[5]["h_m"]
    noisy = _rows(runs["noise"])
    assert sum(a["h_m"] != b["h_m"] for a, b in zip(first, noisy, strict=True)) > len(first) // 2
