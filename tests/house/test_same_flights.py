"""``tools/same_flights.py`` tells the same flights from different ones: a stored
reference log and its copy are the same, the copy with one cell nudged or one row lost
is not, and a run missing from the second tree counts as a difference."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TOOL = ROOT / "tools" / "same_flights.py"
LOG = ROOT / "tests" / "data" / "reference" / "climb.csv"


def _tree(base: Path, text: str, summary: dict) -> Path:
    run = base / "climb"
    run.mkdir(parents=True)
    (run / "flight.csv").write_text(text)
    (run / "summary.json").write_text(json.dumps(summary))
    return base


def _compare(a, b):
    out = subprocess.run([sys.executable, str(TOOL), str(a), str(b)], capture_output=True,
                         text=True, timeout=60)
    return out.returncode, out.stdout


def test_the_same_flight_and_a_changed_one(tmp_path):
    text = LOG.read_text()
    summary = {"status": "complete", "wall_s": 1.0, "legs": [{"max_h_err_m": 2.0}]}
    a = _tree(tmp_path / "a", text, summary)
    same = _tree(tmp_path / "same", text, {**summary, "wall_s": 9.0})   # wall time aside
    assert _compare(a, same) == (0, "2/2 the same (wall times aside)\n")
    rows = text.splitlines()
    h = rows[0].split(",").index("h_m")
    cells = rows[5].split(",")
    cells[h] = repr(float(cells[h]) + 1e-6)
    nudged = _tree(tmp_path / "nudged", "\n".join(rows[:5] + [",".join(cells)] + rows[6:]),
                   {**summary, "legs": [{"max_h_err_m": 2.5}]})
    rc, out = _compare(a, nudged)
    assert rc == 1 and "climb/flight.csv: row 5 (h_m)" in out
    assert "climb/summary.json: /legs[0]/max_h_err_m: 2.0 != 2.5" in out
    short = _tree(tmp_path / "short", "\n".join(rows[:-1]) + "\n", summary)
    assert "rows" in _compare(a, short)[1]
    shutil.rmtree(short / "climb")
    rc, out = _compare(a, short)
    assert rc == 1 and "climb/flight.csv: missing" in out
