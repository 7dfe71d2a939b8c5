"""Duel INL-MPC against the linear MPC and the PID on every envelope mission.

    python tools/envelope_duel.py [--out DIR] [--missions a,b,...]
                                  [--controllers inl-mpc,lmpc,pid] [--aircraft NAME]

For each missions/envelope/*.yaml, ``autopilot duel``'s runner flies inl-mpc, lmpc and
pid (the same mission, bounds, rates and, for the PID, the same bank limit); every
flight is judged by autopilot.analysis.criteria.  Written: DIR/envelope_duel.json (per mission
and controller: the worst level-leg altitude error, the settle times of the heading
and speed changes, the floors failed) and a markdown table on stdout, the table of
docs/results.md, "Flying the whole envelope".  About 35 s on this project's machine.
``--aircraft`` flies the same files on another aircraft (as ``autopilot fly
--aircraft``); a mission outside that aircraft's envelope is reported as such, not
flown.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
CONTROLLERS = ("inl-mpc", "lmpc", "pid")


def figures(verdict) -> dict:
    """The duel's figures of one judged flight: worst level |dh|, settle times, fails."""
    level = [c.measured for c in verdict.checks if c.what.startswith("level |h")]
    settle = [c.measured for c in verdict.checks if "after (s)" in c.what]
    return {"max_level_dh_m": max(level) if level else None,
            "settle_s": sum(settle) if settle else None,
            "settle_each_s": settle,
            "failed": [f"{c.leg}: {c.what} {c.measured:.2f} (floor {c.floor:g})"
                       for c in verdict.failures()]}


def run(out: Path, names=None, controllers=CONTROLLERS, aircraft=None) -> dict:
    """Fly every envelope mission with each controller; the report."""
    from autopilot.analysis.criteria import judge
    from autopilot.apps.duel import run_duel
    from autopilot.core.errors import AutopilotError
    from autopilot.mission import load_mission
    from autopilot.record.log import read_log

    paths = sorted((REPO / "missions" / "envelope").glob("*.yaml"))
    if names:
        paths = [p for p in paths if p.stem in names]
    report = {"what": f"missions/envelope/* flown by {', '.join(controllers)}; figures "
                      "from autopilot.analysis.criteria.judge on each flight.csv",
              "aircraft": aircraft or "c172p", "controllers": list(controllers),
              "missions": {}, "not_flown": {}}
    for path in paths:
        try:
            mission = load_mission(path, aircraft=aircraft)
        except AutopilotError as exc:   # outside this aircraft's envelope
            report["not_flown"][path.stem] = str(exc)
            print(f"{path.stem}: not flown: {exc}", file=sys.stderr)
            continue
        t0 = time.perf_counter()
        run_duel(mission, out / path.stem, list(controllers))
        rows = {}
        for name in controllers:
            csv = out / path.stem / name / "flight.csv"
            rows[name] = figures(judge(mission, read_log(csv))) if csv.is_file() else {
                "error": "no flight log"}
        report["missions"][path.stem] = {"rows": rows, "wall_s": time.perf_counter() - t0}
        print(f"{path.stem}: done in {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    return report


def _f(v, spec=".1f"):
    return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) else format(
        v, spec)


def table(report: dict) -> str:
    """Markdown: per mission, max level |dh| and summed settle time per controller."""
    ctrls = report.get("controllers", CONTROLLERS)
    head = ("| mission | " + " | ".join(f"{c} max\\|dh\\| m / settle s" for c in ctrls)
            + " | INL-MPC no worse |")
    lines = [head, "|" + "---|" * (len(ctrls) + 2)]
    for name, m in report["missions"].items():
        r = m["rows"]
        cells = []
        for c in ctrls:
            x = r[c]
            cell = f"{_f(x.get('max_level_dh_m'))} / {_f(x.get('settle_s'))}"
            if x.get("failed"):
                cell += f" ({len(x['failed'])} floor{'s' * (len(x['failed']) > 1)} failed)"
            cells.append(cell)
        mine = r["inl-mpc"]
        ok = True
        for c in ctrls[1:]:
            for key in ("max_level_dh_m", "settle_s"):
                a, b = mine.get(key), r[c].get(key)
                if a is not None and b is not None and a > b + 1e-9:
                    ok = False
        lines.append(f"| {name} | " + " | ".join(cells) + f" | {'yes' if ok else 'no'} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    """Parse the arguments, fly, write the JSON, print the table."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", default="runs/envelope-duel", help="output directory")
    p.add_argument("--missions", help="comma-separated envelope mission names (default all)")
    p.add_argument("--controllers", default=",".join(CONTROLLERS),
                   help="comma-separated controllers (default inl-mpc,lmpc,pid)")
    p.add_argument("--aircraft", default=None, help="fly the files on this aircraft")
    args = p.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    names = set(args.missions.split(",")) if args.missions else None
    report = run(out, names, tuple(args.controllers.split(",")), args.aircraft)
    (out / "envelope_duel.json").write_text(json.dumps(report, indent=2) + "\n")
    print(table(report))
    for name, why in report["not_flown"].items():
        print(f"not flown: {name}: {why}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
