"""Short flights on the truth (``sensors: ideal``) whose logs are held to stored copies.

Each one is a real mission file of ``missions/`` flown for its first seconds: the
paper's climb, a route and a fault.  ``tests/flight/test_reference_flights.py`` flies them
and compares ``flight.csv`` column by column with ``tests/data/reference/<name>.csv``
(the timing columns aside).  A change that moves a flight on purpose re-baselines
them, with the reason in its commit message::

    python tests/reference_flights.py      # rewrites tests/data/reference/*.csv
"""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

from autopilot.record.columns import TIMING_COLUMNS

ROOT = Path(__file__).resolve().parent.parent
STORED = Path(__file__).resolve().parent / "data" / "reference"
#: name -> (mission file, seconds flown): long enough for a set-point switch, a turn
#: onto a route's first track, a jam and the controller's answer to it
FLIGHTS = {
    "climb": ("missions/climb.yaml", 12.0),
    "square": ("missions/routes/square.yaml", 20.0),
    "aileron-jam": ("missions/faults/aileron-jam.yaml", 16.0),
}


def fly_reference(name: str, out_dir: Path) -> Path:
    """Fly one reference flight into ``out_dir``; returns its ``flight.csv``."""
    from autopilot.flight import fly
    from autopilot.mission import load_mission
    from autopilot.sensors import IDEAL

    path, seconds = FLIGHTS[name]
    mission = dataclasses.replace(load_mission(ROOT / path), sensors=IDEAL)
    fly(mission, out_dir, plots=False, stop_after_s=seconds)
    return Path(out_dir) / "flight.csv"


def comparable(csv_text: str) -> list[list[str]]:
    """The rows of a ``flight.csv`` without its timing columns."""
    rows = [line.split(",") for line in csv_text.strip().splitlines()]
    keep = [j for j, c in enumerate(rows[0]) if c not in TIMING_COLUMNS]
    return [[r[j] for j in keep] for r in rows]


def main() -> int:
    import tempfile

    STORED.mkdir(parents=True, exist_ok=True)
    for name in FLIGHTS:
        with tempfile.TemporaryDirectory() as tmp:
            text = fly_reference(name, Path(tmp) / name).read_text()
        rows = comparable(text)
        (STORED / f"{name}.csv").write_text("\n".join(",".join(r) for r in rows) + "\n")
        print(f"{name}: {len(rows) - 1} rows")
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    raise SystemExit(main())
