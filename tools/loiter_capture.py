"""Fly the loiter capture matrix: from any bearing, distance and heading, both ways, in wind.

    python tools/loiter_capture.py [--out DIR] [--workers 2] [--only PATTERN]
                                   [--random N [--seed S]] [--after-goto]

Every case is a one-leg mission written as YAML into DIR/<case>/mission.yaml, loaded
by the mission loader and flown by :func:`autopilot.flight.fly` on the c172p with the
default (realistic) sensors: a loiter of radius 600 m at 45 m/s and 1000 m, the
aircraft starting at the origin heading ``psi``, the circle's centre placed so that
the aircraft is at the case's bearing and distance from it (the centre at
``-(distance * direction(bearing))``).  The matrix: 8 bearings (0, 45, .., 315 deg)
x 3 distances (the centre, the circle, 3 radii out) x 2 headings ("cw": bearing + 90
deg, the clockwise tangent of the circle through the aircraft, i.e. the right way for
a right-hand circle; "ccw": bearing - 90 deg, its reverse) x 2 directions (right,
left) x 2 winds (calm; 8 m/s from the west): 192 flights.

A case passes when, from ``t_cap = (distance + 2 R) / V + 150 s`` to its end
(``t_cap + 60 s``), the aircraft (the true position) stays within 25 m of the circle
and circles the asked way (every row's angle about the centre moves in the circle's
direction), and it never flew farther than ``distance + 4 R`` from the centre.
Written: DIR/loiter_capture.json (every case's figures); printed: the pass count and
the worst cases.  ``--random N`` flies N cases off the grid instead (any bearing,
distance to 3 R and heading), judged the same.  About 4 s of wall time per flight on
this project's machine (10-15 s with other work on it).  ``--after-goto`` flies
every case after a 3 km goto leg along the initial heading (the case's geometry at
the goto's point): a loiter joined from a route, as users fly them.
"""

from __future__ import annotations

import argparse
import fnmatch
import json
import math
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

RADIUS_M, VT_MPS, H_M = 600.0, 45.0, 1000.0
BEARINGS_DEG = tuple(range(0, 360, 45))
DISTANCES = {"centre": 0.0, "circle": 1.0, "3R": 3.0}     # radii from the centre
HEADINGS = {"cw": 90.0, "ccw": -90.0}                      # from the bearing, deg
DIRECTIONS = ("right", "left")
WINDS = {"calm": None, "wind8": [0.0, 8.0, 0.0]}           # 8 m/s from the west
TOLERANCE_M = 25.0
SETTLE_S = 150.0
AFTER_S = 60.0


def cases() -> list:
    """The matrix: one dict per flight (name, geometry, the times)."""
    out = []
    for wind, w in WINDS.items():
        for direction in DIRECTIONS:
            for dist_name, k in DISTANCES.items():
                for b in BEARINGS_DEG:
                    for head, dh in HEADINGS.items():
                        d = k * RADIUS_M
                        t_cap = (d + 2.0 * RADIUS_M) / VT_MPS + SETTLE_S
                        out.append({"name": f"{wind}-{direction}-{dist_name}-b{b:03d}-{head}",
                                    "bearing_deg": b, "distance_m": d,
                                    "psi_deg": (b + dh) % 360.0, "heading": head,
                                    "direction": direction, "wind_ned_mps": w,
                                    "t_cap_s": t_cap, "duration_s": t_cap + AFTER_S})
    return out


def random_cases(n: int, seed: int) -> list:
    """``n`` cases off the matrix's grid: bearing, distance (0 to 3 R) and heading drawn
    uniformly, the direction and the wind (calm or the matrix's) at random."""
    import numpy as np

    rng = np.random.default_rng(seed)
    out = []
    for k in range(n):
        b, d = float(rng.uniform(0.0, 360.0)), float(rng.uniform(0.0, 3.0 * RADIUS_M))
        psi, direction = float(rng.uniform(0.0, 360.0)), str(rng.choice(DIRECTIONS))
        wind = str(rng.choice(list(WINDS)))
        t_cap = (d + 2.0 * RADIUS_M) / VT_MPS + SETTLE_S
        out.append({"name": f"random{seed}-{k:03d}-{wind}-{direction}", "bearing_deg": b,
                    "distance_m": d, "psi_deg": psi, "heading": f"{psi:.1f}",
                    "direction": direction, "wind_ned_mps": WINDS[wind],
                    "t_cap_s": t_cap, "duration_s": t_cap + AFTER_S})
    return out


#: ``--after-goto``: the loiter follows a goto this far along the initial heading, m
GOTO_M = 3000.0


def mission_yaml(case: dict) -> str:
    """The case's mission file (after a goto leg when ``case["goto_m"]`` is set)."""
    b = math.radians(case["bearing_deg"])
    go = float(case.get("goto_m") or 0.0)
    psi = math.radians(case["psi_deg"])
    gn, ge = go * math.cos(psi), go * math.sin(psi)
    cn = gn - case["distance_m"] * math.cos(b)
    ce = ge - case["distance_m"] * math.sin(b)
    wind = "" if case["wind_ned_mps"] is None else \
        f", wind_ned_mps: {list(case['wind_ned_mps'])}"
    goto = "" if not go else (
        f"  - name: in\n    goto: {{north_m: {gn:.3f}, east_m: {ge:.3f}}}\n"
        f"    setpoints: {{vt_mps: {VT_MPS:g}, h_m: {H_M:g}}}\n")
    return (f"mission: lc-{case['name']}\n"
            f"initial: {{h_m: {H_M:g}, vt_mps: {VT_MPS:g}, psi_deg: {case['psi_deg']:g}"
            f"{wind}}}\n"
            "legs:\n" + goto +
            "  - name: orbit\n"
            f"    loiter: {{north_m: {cn:.3f}, east_m: {ce:.3f}, radius_m: {RADIUS_M:g}, "
            f"direction: {case['direction']}}}\n"
            f"    setpoints: {{vt_mps: {VT_MPS:g}, h_m: {H_M:g}}}\n"
            f"    end: {{duration_s: {case['duration_s']:.1f}}}\n")


def judge_case(case: dict, log: dict, center) -> dict:
    """The case's figures from its log: pass, |r - R| after t_cap, the wrong-way rows,
    the farthest distance."""
    import numpy as np

    dn, de = log["xN_m"] - center[0], log["yE_m"] - center[1]
    r = np.hypot(dn, de)
    turn = 1 if case["direction"] == "right" else -1
    theta = np.unwrap(np.arctan2(de, dn))
    after = log["t_s"] >= case["t_cap_s"]
    err = float(np.max(np.abs(r[after] - RADIUS_M))) if np.any(after) else math.inf
    wrong = int(np.sum(turn * np.diff(theta[after]) <= 0.0)) if np.any(after) else 0
    far = float(np.max(r))
    limit = case["distance_m"] + 4.0 * RADIUS_M
    near = np.flatnonzero((np.abs(r - RADIUS_M) <= TOLERANCE_M)
                          & (turn * np.gradient(theta) > 0.0))
    return {"ok": bool(err <= TOLERANCE_M and wrong == 0 and far <= limit),
            "max_abs_r_minus_R_after_m": err, "wrong_way_rows_after": wrong,
            "max_distance_m": far, "distance_limit_m": limit,
            "first_within_25m_s": float(log["t_s"][near[0]]) if near.size else None,
            "max_abs_phi_deg": float(np.max(np.abs(log["phi_deg"])))}


def fly_case(case: dict, out: str) -> dict:
    """Write, load and fly one case; its figures."""
    from autopilot.flight import fly
    from autopilot.mission import load_mission
    from autopilot.record.log import read_log

    run = Path(out) / case["name"]
    run.mkdir(parents=True, exist_ok=True)
    path = run / "mission.yaml"
    path.write_text(mission_yaml(case))
    mission = load_mission(path)
    t0 = time.perf_counter()
    fly(mission, run / "flight", plots=False)
    summary = json.loads((run / "flight" / "summary.json").read_text())
    leg = summary["legs"][-1]
    center = leg["route"]["center_ne_m"]
    log = read_log(run / "flight" / "flight.csv")
    if case.get("goto_m"):           # the loiter's rows, its time from its start
        rows = log["leg"] == len(summary["legs"]) - 1
        log = {k: v[rows] for k, v in log.items()}
        log["t_s"] = log["t_s"] - log["t_s"][0]
    fig = judge_case(case, log, center)
    entry = leg["route"].get("entry") or []
    return {**case, **fig, "reached_at_s": leg.get("reached_at_s"),
            "entry": [e["kind"] + ("" if e["kind"] == "line" else "-" + e["direction"])
                      for e in entry],
            "complete": summary.get("complete"), "wall_s": time.perf_counter() - t0}


def report(results: list) -> str:
    """The pass count and the worst cases, as text."""
    ok = sum(r["ok"] for r in results)
    lines = [f"{ok} of {len(results)} cases passed"]
    worst = sorted(results, key=lambda r: (r["ok"], -r["max_abs_r_minus_R_after_m"]))
    lines.append("worst: case, max |r - R| after t_cap (m), wrong-way rows, farthest / "
                 "limit (m), reached at (s), max |phi| (deg)")
    for r in worst[:10]:
        lines.append(f"  {'pass' if r['ok'] else 'FAIL'} {r['name']}: "
                     f"{r['max_abs_r_minus_R_after_m']:.1f}, {r['wrong_way_rows_after']}, "
                     f"{r['max_distance_m']:.0f} / {r['distance_limit_m']:.0f}, "
                     f"{r['reached_at_s']}, {r['max_abs_phi_deg']:.1f}")
    return "\n".join(lines)


def main(argv=None) -> int:
    """Command line: fly the matrix (or the cases --only names), write the JSON, print."""
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", type=Path, default=Path("runs/loiter-capture"),
                   help="output directory (default runs/loiter-capture)")
    p.add_argument("--workers", type=int, default=2, help="processes (default 2)")
    p.add_argument("--only", metavar="PATTERN",
                   help="fly only the cases whose name matches this shell pattern, "
                        "e.g. 'wind8-right-circle-*'")
    p.add_argument("--random", type=int, metavar="N",
                   help="fly N cases of random bearing, distance and heading instead of "
                        "the matrix")
    p.add_argument("--seed", type=int, default=1, help="the random cases' seed (default 1)")
    p.add_argument("--after-goto", action="store_true",
                   help=f"each loiter follows a goto {GOTO_M:g} m along the initial heading "
                        "(the aircraft's bearing, distance and heading are then those at the "
                        "goto's point; the case judged on the loiter leg, its times from "
                        "its start)")
    args = p.parse_args(argv)
    pool_of = random_cases(args.random, args.seed) if args.random else cases()
    if args.after_goto:
        pool_of = [{**c, "name": "goto-" + c["name"], "goto_m": GOTO_M} for c in pool_of]
    todo = [c for c in pool_of if args.only is None or fnmatch.fnmatch(c["name"], args.only)]
    if not todo:
        print(f"loiter_capture: --only {args.only!r} matches no case", file=sys.stderr)
        return 2
    args.out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=max(1, args.workers)) as pool:
        results = list(pool.map(fly_case, todo, [str(args.out)] * len(todo)))
    doc = {"what": "tools/loiter_capture.py: loiter capture matrix on the c172p, "
                   f"R {RADIUS_M:g} m, vt {VT_MPS:g} m/s, h {H_M:g} m, default sensors",
           "passed": sum(r["ok"] for r in results), "cases": len(results),
           "wall_s": time.perf_counter() - t0, "results": results}
    (args.out / "loiter_capture.json").write_text(json.dumps(doc, indent=1) + "\n")
    print(report(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
