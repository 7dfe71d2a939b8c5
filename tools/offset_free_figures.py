"""The offset-free floors, flown: unknown loadings on every leg kind.

One mission of six legs (a hold, a 100 m climb, a 90 deg heading change, a speed
change 45 -> 52 m/s, a 100 m descent, a speed change 52 -> 42 m/s, 120 s each) is
flown with every loading of a grid (payload -80..+200 kg, the CG at both ends of its
range and in the middle; the plant's only: the controller's model keeps its nominal
mass), in calm air and in a steady 10 m/s wind, on ideal and on realistic sensors.
Each leg is judged from the true state in flight.csv from 60 s after its start:
the largest |h - h_sp| and |vt - vt_sp| (floors: 0.3 m / 0.1 m/s ideal, 1.0 m /
0.3 m/s realistic).  Writes a JSON of every flight's figures and prints the worst.

    python tools/offset_free_figures.py --out runs/offset-free.json [--quick]
        [--seeds 1] [--controller offset_free=false]
"""

from __future__ import annotations

import argparse
import itertools
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from autopilot.flight import fly
from autopilot.mission import parse_mission
from autopilot.record.log import read_log

LEG_S = 120.0
JUDGED_FROM_S = 60.0
LEGS = [
    ("hold", {"vt_mps": 45, "psi_deg": 0, "h_m": 1000}),
    ("climb", {"vt_mps": 45, "psi_deg": 0, "h_m": 1100}),
    ("heading", {"vt_mps": 45, "psi_deg": 90, "h_m": 1100}),
    ("speed-up", {"vt_mps": 52, "psi_deg": 90, "h_m": 1100}),
    ("descent", {"vt_mps": 52, "psi_deg": 90, "h_m": 1000}),
    ("slow-down", {"vt_mps": 42, "psi_deg": 90, "h_m": 1000}),
]
PAYLOADS_KG = (-80.0, 0.0, 100.0, 200.0)
CGS_M = (-0.13, 0.0, 0.18)
#: calm, and 10 m/s from 315 deg (the air moves toward 135: a crosswind, then a head
#: or tail wind after the heading change)
WINDS = {"calm": [0.0, 0.0, 0.0], "10mps": [-7.071, 7.071, 0.0]}
FLOORS = {"ideal": (0.3, 0.1), "realistic": (1.0, 0.3)}


def mission(payload_kg, cg_m, wind, sensors, seed, controller):
    """The six-leg mission with one loading, wind and sensor set."""
    doc = {"mission": "offset-free", "initial": {"h_m": 1000, "vt_mps": 45, "psi_deg": 0,
                                                 "wind_ned_mps": wind},
           "plant": {"payload_kg": payload_kg, "cg_x_m": cg_m},
           "sensors": sensors if sensors == "ideal" else {"seed": seed},
           "controller": dict(controller),
           "legs": [{"name": n, "setpoints": sp, "end": {"duration_s": LEG_S}}
                    for n, sp in LEGS]}
    return parse_mission(doc, "offset-free")


def judge(data) -> dict:
    """Per leg: the largest |h - h_sp| and |vt - vt_sp| from 60 s after its start."""
    out = {}
    t = data["t_s"]
    for i, (name, _) in enumerate(LEGS):
        sel = (data["leg"] == i) & (t >= i * LEG_S + JUDGED_FROM_S - 1e-9)
        out[name] = {"h_m": float(np.max(np.abs(data["h_m"][sel] - data["h_sp_m"][sel]))),
                     "vt_mps": float(np.max(np.abs(data["vt_mps"][sel]
                                                   - data["vt_sp_mps"][sel])))}
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="the JSON file to write")
    ap.add_argument("--quick", action="store_true", help="the extreme loadings only")
    ap.add_argument("--seeds", type=int, default=1, help="sensor seeds 0..N-1 (realistic)")
    ap.add_argument("--controller", action="append", default=[], metavar="NAME=VALUE",
                    help="a controller setting for every flight (repeatable)")
    args = ap.parse_args(argv)
    controller = {}
    for item in args.controller:
        k, v = item.split("=", 1)
        controller[k] = json.loads(v)
    payloads = (-80.0, 200.0) if args.quick else PAYLOADS_KG
    cgs = (-0.13, 0.18) if args.quick else CGS_M
    flights, worst = [], {s: {"h_m": 0.0, "vt_mps": 0.0} for s in FLOORS}
    t0 = time.perf_counter()
    for sensors in FLOORS:
        seeds = range(args.seeds) if sensors == "realistic" else (0,)
        for p, c, (wname, wind), seed in itertools.product(payloads, cgs, WINDS.items(),
                                                            seeds):
            with tempfile.TemporaryDirectory() as tmp:
                res = fly(mission(p, c, wind, sensors, seed, controller), tmp, plots=False)
                legs = judge(read_log(Path(tmp) / "flight.csv"))
            row = {"sensors": sensors, "seed": seed, "payload_kg": p, "cg_x_m": c,
                   "wind": wname, "status": res.status,
                   "fallbacks": res.summary["fallbacks"]["total"], "legs": legs}
            flights.append(row)
            for k in ("h_m", "vt_mps"):
                worst[sensors][k] = max(worst[sensors][k], *(v[k] for v in legs.values()))
            print(f"{sensors:9s} seed {seed} payload {p:+6.0f} kg cg {c:+.2f} m {wname:5s} "
                  f"{res.status} fb {row['fallbacks']}: " + " ".join(
                      f"{n} {v['h_m']:.2f}/{v['vt_mps']:.3f}" for n, v in legs.items()),
                  flush=True)
    report = {"command": " ".join(["python", "tools/offset_free_figures.py", *sys.argv[1:]]),
              "floors": FLOORS, "judged_from_s": JUDGED_FROM_S, "worst": worst,
              "all_complete": all(f["status"] == "complete" for f in flights),
              "fallbacks": sum(f["fallbacks"] for f in flights),
              "wall_s": time.perf_counter() - t0, "flights": flights}
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(report, indent=1))
    for s, w in worst.items():
        print(f"worst {s}: |h - h_sp| {w['h_m']:.3f} m, |vt - vt_sp| {w['vt_mps']:.3f} m/s "
              f"(floors {FLOORS[s][0]} m, {FLOORS[s][1]} m/s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
