"""Fly every route mission with INL-MPC and the L1 baseline; judge and compare.

    python tools/route_figures.py [--out DIR] [--missions square,racetrack,...]
                                  [--controllers inl-mpc,pid]

For each missions/routes/*.yaml, the flight runner flies the controllers as
``autopilot duel`` builds them (default inl-mpc and pid, the PID baseline flying
ArduPlane's L1 law on route legs; ``--l1-period`` flies it with another L1 period)
into DIR/<mission>/<controller>/ with their plots, and every flight is judged by
:mod:`autopilot.analysis.routejudge` (the route floors).
Written: DIR/route_figures.json (per mission and controller: every check with its
floor, the cross-track figures) and, on stdout, the markdown tables of
docs/routes.md ("Results"): the floors' figures of INL-MPC, and INL-MPC against L1
on the cross-track error.  About a minute of wall time per controller on this
project's machine (2 cores).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
CONTROLLERS = ("inl-mpc", "pid")


def cross_track_figures(mission, log) -> dict:
    """Max and RMS |cross-track| of a flight's route legs.

    ``after_capture``: every route leg's rows from its capture (the first row within
    ``autopilot.analysis.routes.CAPTURE_M`` of its track, its ground track within
    ``autopilot.analysis.routes.CAPTURE_COURSE_DEG`` of the track's direction) to its end, pooled;
    ``straight``: the rows
    the judge's straight windows hold (from 1000 m after a segment's start, 2000 m
    after a reversal, to 300 m before its end), pooled.
    """
    import numpy as np

    from autopilot.analysis.routejudge import (
        SHARP_TURN_DEG,
        STRAIGHT_FROM_M,
        STRAIGHT_FROM_SHARP_M,
        STRAIGHT_TO_END_M,
        turn_at_start,
    )
    from autopilot.analysis.routes import (
        course_error,
        cross_track,
        cross_track_metrics,
        leg_rows,
        leg_tracks,
        positions,
    )
    from autopilot.guidance.primitives import Line

    tracks = leg_tracks(mission, log)
    after, straight = [], []
    for i, track in tracks.items():
        rows = leg_rows(log, i)
        e = cross_track(track, log, rows)
        m = cross_track_metrics(e, log["t_s"][rows], log["t_s"][rows[0]],
                                course_error(track, log, rows))
        if m["captured_at_s"] is not None:
            k = int(np.searchsorted(log["t_s"][rows], log["t_s"][rows[0]]
                                    + m["captured_at_s"] - 1e-9))
            after.append(e[k:])
        if isinstance(track, Line):
            turn = turn_at_start(mission, tracks, i)
            sharp = turn is not None and abs(turn) > math.radians(SHARP_TURN_DEG)
            along = track.along(positions(log, rows))
            start = STRAIGHT_FROM_SHARP_M if sharp else STRAIGHT_FROM_M
            win = (along >= start) & (along <= track.length - STRAIGHT_TO_END_M)
            straight.append(e[win])

    def fig(parts):
        e = np.concatenate(parts) if parts else np.zeros(0)
        return ({"max_m": float(np.max(np.abs(e))), "rms_m": float(np.sqrt(np.mean(e * e))),
                 "rows": int(e.size)} if e.size else None)
    return {"after_capture": fig(after), "straight": fig(straight)}


def _controller(name: str, mission, run_dir: Path, l1_period_s):
    """A controller by its duel name; the PID with another L1 period when asked."""
    from autopilot.apps.duel import make_named_controller

    if name == "pid" and l1_period_s is not None:
        import copy
        import dataclasses

        from autopilot.control.baselines.pid import PIDAutopilot, PIDGains

        gains = dataclasses.replace(PIDGains.load(), l1_period_s=float(l1_period_s))
        return PIDAutopilot(copy.deepcopy(mission.settings), gains), None
    return make_named_controller(name, mission, run_dir / ".jsbsim")


def run(out: Path, names=None, controllers=CONTROLLERS, l1_period_s=None) -> dict:
    """Fly and judge every route mission; the report."""
    from autopilot.analysis.routejudge import judge
    from autopilot.core.errors import AutopilotError
    from autopilot.flight import fly
    from autopilot.mission import load_mission
    from autopilot.record.log import read_log

    paths = sorted((REPO / "missions" / "routes").glob("*.yaml"))
    if names:
        paths = [p for p in paths if p.stem in names]
    report = {"what": "missions/routes/* flown by " + ", ".join(controllers) + "; "
                      "checks from autopilot.analysis.routejudge.judge on each flight.csv",
              "missions": {}}
    for path in paths:
        mission = load_mission(path)
        t0 = time.perf_counter()
        rows = {}
        for name in controllers:
            run_dir = out / path.stem / name
            try:
                ctl, plant = _controller(name, mission, run_dir, l1_period_s)
                fly(mission, run_dir, controller=ctl, plant=plant, plots=True,
                    extra={"controller": name})
            except AutopilotError as exc:
                rows[name] = {"error": " ".join(str(exc).split())}
                continue
            log = read_log(run_dir / "flight.csv")
            summary = json.loads((run_dir / "summary.json").read_text())
            verdict = judge(mission, log, summary.get("complete"))
            mpc_ms = [leg["ctrl_ms"]["median"] for leg in summary["legs"] if "ctrl_ms" in leg]
            rows[name] = {"ok": verdict.ok,
                          "checks": [{"leg": c.leg, "what": c.what, "measured": c.measured,
                                      "floor": c.floor, "unit": c.unit, "ok": c.ok}
                                     for c in verdict.checks],
                          "failed": [str(c) for c in verdict.failures()],
                          "cross_track": cross_track_figures(mission, log),
                          "leg_mpc_ms_median": mpc_ms}
        report["missions"][path.stem] = {"file": str(path.relative_to(REPO)), "rows": rows,
                                         "wall_s": time.perf_counter() - t0}
        print(f"{path.stem}: done in {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    return report


def _worst(checks, prefix) -> str:
    vals = [c for c in checks if c["what"].startswith(prefix)]
    if not vals:
        return "-"
    c = max(vals, key=lambda c: c["measured"])
    return f"{c['measured']:.2f} ({c['floor']:g})"


def tables(report: dict, controllers=CONTROLLERS) -> str:
    """The markdown tables of docs/routes.md from a report."""
    lines = ["| mission | straight max \\|xtrack\\| (floor) | straight RMS | turn overshoot "
             "| loiter \\|r - R\\| | level \\|dh\\| | max \\|phi\\| | max \\|beta\\| | "
             "fallbacks | all floors |", "|---|---|---|---|---|---|---|---|---|---|"]
    main = controllers[0]
    for name, m in report["missions"].items():
        r = m["rows"].get(main, {})
        if "checks" not in r:
            lines.append(f"| {name} | {r.get('error', '-')} |" + " |" * 8)
            continue
        ch = r["checks"]
        lines.append(f"| {name} | {_worst(ch, 'straight |xtrack|')} | "
                     f"{_worst(ch, 'straight xtrack RMS')} | {_worst(ch, 'turn of')} | "
                     f"{_worst(ch, 'loiter')} | {_worst(ch, 'level')} | "
                     f"{_worst(ch, '|phi|')} | {_worst(ch, '|beta|')} | "
                     f"{_worst(ch, 'fallbacks')} | {'pass' if r['ok'] else 'FAIL'} |")
    if len(controllers) > 1:
        other = controllers[1]
        lines += ["", f"| mission | {main} max / RMS after capture (m) | {other} max / RMS "
                  f"after capture (m) | {main} max / RMS straight (m) | {other} max / RMS "
                  "straight (m) |", "|---|---|---|---|---|"]
        for name, m in report["missions"].items():
            cells = []
            for key in ("after_capture", "straight"):
                for c in (main, other):
                    x = (m["rows"].get(c) or {}).get("cross_track", {}).get(key)
                    cells.append(f"{x['max_m']:.2f} / {x['rms_m']:.2f}" if x else "-")
            lines.append(f"| {name} | {cells[0]} | {cells[1]} | {cells[2]} | {cells[3]} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    """Command line: fly, judge, write the JSON, print the tables."""
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", type=Path, default=Path("runs/route-figures"),
                   help="output directory (default runs/route-figures)")
    p.add_argument("--missions", help="comma-separated subset of missions/routes/ stems")
    p.add_argument("--controllers", default=",".join(CONTROLLERS),
                   help="comma-separated controllers, the first one judged (default "
                        "inl-mpc,pid)")
    p.add_argument("--l1-period", type=float, metavar="S",
                   help="the PID baseline's L1 period (default its gains': 30 s)")
    args = p.parse_args(argv)
    names = [n.strip() for n in args.missions.split(",")] if args.missions else None
    controllers = tuple(c.strip() for c in args.controllers.split(",") if c.strip())
    report = run(args.out, names, controllers, args.l1_period)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "route_figures.json").write_text(json.dumps(report, indent=2) + "\n")
    print(tables(report, controllers))
    return 0


if __name__ == "__main__":
    sys.exit(main())
