"""Are two trees of flights the same flights?  Every ``flight.csv`` under A against its
namesake under B, row for row, the wall-time columns aside; every ``summary.json``
too, its wall times, paths and dates aside.

For a change that must not move a flight (a refactoring): fly the same missions with
the code before and after into two folders, then::

    python tools/same_flights.py RUNS_BEFORE RUNS_AFTER [--json out.json]

It prints one line per difference (the first differing row and column, or key) and a
count, writes them as JSON with ``--json``, and exits 1 when anything differs or a run
is missing from B.
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path

from autopilot.record.columns import TIMING_COLUMNS

#: summary keys that hold wall time, where the run was written, or when
VOLATILE_KEYS = ("wall", "_ms", "real_time", "realtime", "written", "mission", "out", "dir",
                 "path", "plots", "command", "version", "started", "host")


def _rows(path: Path) -> list[list[str]]:
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    keep = [j for j, c in enumerate(rows[0]) if c not in TIMING_COLUMNS]
    return [[r[j] for j in keep] for r in rows]


def csv_difference(a: Path, b: Path) -> str | None:
    """Where two logs first differ (None: the same flight)."""
    ra, rb = _rows(a), _rows(b)
    if ra[0] != rb[0]:
        return "different columns"
    for k, (x, y) in enumerate(zip(ra, rb, strict=False)):   # unequal lengths: below
        for col, p, q in zip(ra[0], x, y, strict=True):
            if p != q:
                return f"row {k} ({col}): {p} != {q}"
    return None if len(ra) == len(rb) else f"{len(ra) - 1} rows != {len(rb) - 1}"


def _strip(obj):
    if isinstance(obj, dict):
        return {k: _strip(v) for k, v in obj.items()
                if not any(s in k for s in VOLATILE_KEYS)}
    if isinstance(obj, list):
        return [_strip(v) for v in obj]
    return obj


def summary_difference(a: Path, b: Path) -> str | None:
    """The first key where two summaries differ (None: the same)."""
    def first(x, y, where):
        if isinstance(x, dict) and isinstance(y, dict):
            for k in sorted(set(x) | set(y)):
                if x.get(k) != y.get(k):
                    return first(x.get(k), y.get(k), f"{where}/{k}")
        if isinstance(x, list) and isinstance(y, list) and len(x) == len(y):
            for i, (p, q) in enumerate(zip(x, y, strict=True)):
                if p != q:
                    return first(p, q, f"{where}[{i}]")
        return f"{where or '/'}: {str(x)[:60]} != {str(y)[:60]}"

    sa = _strip(json.loads(a.read_text(encoding="utf-8")))
    sb = _strip(json.loads(b.read_text(encoding="utf-8")))
    return None if sa == sb else first(sa, sb, "")


def compare_trees(a: Path, b: Path) -> tuple[int, list[str]]:
    """(files compared, one line per difference) for every log and summary under ``a``."""
    diffs, n = [], 0
    for name, judge in (("flight.csv", csv_difference), ("summary.json", summary_difference)):
        for fa in sorted(a.rglob(name)):
            n += 1
            fb = b / fa.relative_to(a)
            why = "missing" if not fb.exists() else judge(fa, fb)
            if why is not None:
                diffs.append(f"{fa.relative_to(a)}: {why}")
    return n, diffs


def main(argv=None) -> int:
    """Compare two trees of runs; exit 1 when any run differs."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("before", type=Path)
    ap.add_argument("after", type=Path)
    ap.add_argument("--json", type=Path, help="write the comparison here")
    args = ap.parse_args(argv)
    n, diffs = compare_trees(args.before, args.after)
    for line in diffs:
        print(line)
    print(f"{n - len(diffs)}/{n} the same (wall times aside)")
    if args.json:
        args.json.write_text(json.dumps({"compared": n, "differences": diffs}, indent=2) + "\n")
    return 1 if diffs or n == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
