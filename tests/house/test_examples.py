"""The scripts in examples/ run as a user would run them, and say what is true."""

import json
import os
import re
import subprocess
import sys
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _run(script, *args, cwd, env=None):
    proc = subprocess.run([sys.executable, str(EXAMPLES / script), *map(str, args)],
                          cwd=cwd, capture_output=True, text=True, timeout=120, env=env)
    assert proc.returncode == 0 and "Traceback" not in proc.stderr, proc.stderr
    return proc.stdout


def test_fly_mission_prints_its_summary(tmp_path):
    out = _run("fly_mission.py", tmp_path / "run", cwd=tmp_path)
    s = json.loads((tmp_path / "run" / "summary.json").read_text())
    leg = s["legs"][0]
    assert s["status"] == "complete" and leg["ended_by"] == "settled" and leg["settled"]
    assert f"settled at {leg['settled_at_s']:.1f} s" in out
    assert f"heading overshoot {leg['states']['psi_deg']['overshoot']:.2f} deg" in out
    assert leg["states"]["psi_deg"]["overshoot"] < 2.0 and leg["fallbacks"] == 0
    assert f"{s['steps']} steps" in out
    # the heading settled in the leg's own band (psi_deg within 1 for 5 s)
    psi = leg["states"]["psi_deg"]
    assert psi["band"] == 1.0 and psi["settled_at_s"] <= leg["settled_at_s"]
    assert abs(psi["steady_state_error"]) <= 1.0


def test_fly_mission_without_out_dir_leaves_nothing_behind(tmp_path):
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    env = dict(os.environ, TMPDIR=str(tmp))
    out = _run("fly_mission.py", cwd=tmp_path, env=env)
    assert "example-heading: complete" in out and "removed" in out
    assert list(tmp.iterdir()) == []   # it once left a fly-* directory
    assert sorted(p.name for p in tmp_path.iterdir()) == ["tmp"]


def test_step_controller_reaches_its_set_point_on_its_own_model(tmp_path):
    out = _run("step_controller.py", cwd=tmp_path)
    m = re.search(r"psi (\S+) deg \(set point 30\), h (\S+) m, vt (\S+) m/s", out)
    psi, h, vt = map(float, m.groups())
    assert abs(psi - 30.0) < 0.1 and abs(h - 1000.0) < 1.0 and abs(vt - 45.0) < 0.05
    assert "last QP solved" in out
