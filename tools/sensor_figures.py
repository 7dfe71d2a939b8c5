"""The figures of flying on sensors: the paper's maneuvers, the estimate in the loop.

Flies the paper's climb, heading change and turn (``missions/{climb,heading,turn}.yaml``,
their own controller) on ideal sensors and on the realistic preset with sensor seeds
0..N-1, and measures from each ``flight.csv`` (the true state):

* the settling time as ``docs/results.md`` gives it (climb: 1500 m first reached;
  heading: within 1 deg of 90 from; turn: bank within 1 deg of 15 from) and its
  difference to the ideal flight's (floor: within 2 s);
* the largest |beta|, the level legs' largest |h - h_sp| (heading, turn) and the
  largest |vt - 45| (floors: 1 deg, 3 m, 0.5 m/s);
* the estimation error RMS per state (``summary.json``'s ``estimation``; floors, calm
  air: phi/theta/alpha/beta 0.3 deg, psi 1 deg, vt 0.2 m/s, h 0.5 m) and the controller
  checks' flags behind the EKF (the ``sensor`` column's state flags);
* the heading change again in an 8 m/s wind from 045: the wind estimate's largest
  error from 60 s on (floor 0.5 m/s).

    python tools/sensor_figures.py --out runs/sensor-figures.json [--seeds 5] [--defaults]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from autopilot.analysis.settling import settled_from
from autopilot.core.states import STATE_NAMES, wrap_180
from autopilot.core.yamldoc import read_yaml
from autopilot.flight import fly
from autopilot.mission import parse_mission
from autopilot.record.log import read_log

MISSIONS = Path(__file__).resolve().parents[1] / "missions"
#: the controller checks' flag names (a state: ``vt:jump``), not the EKF's (a sensor)
STATE_FLAGS = set(STATE_NAMES)


def _mission(name, sensors, wind=None, defaults=False):
    path = MISSIONS / f"{name}.yaml"
    doc = read_yaml(path, str(path))
    doc["sensors"] = sensors
    if defaults:   # the maneuver (set points, Q, bounds) on the controller's defaults
        doc.pop("controller", None)
        for leg in doc["legs"]:
            leg.pop("typical", None)
            leg.pop("r", None)
    if wind is not None:
        doc["initial"]["wind_ned_mps"] = wind
    return parse_mission(doc, str(path))


def settle_s(name, d) -> float:
    """The settling figure of results.md's table, s."""
    t = d["t_s"]
    if name == "climb":
        reached = np.flatnonzero(d["h_m"] >= 1500.0)
        return float(t[reached[0]]) if reached.size else float("inf")
    if name == "heading":
        return float(settled_from(t, wrap_180(d["psi_deg"] - 90.0), 1.0))
    return float(settled_from(t, d["phi_deg"] - 15.0, 1.0))


def flight_figures(name, d, summary) -> dict:
    """The figures of one flight (see the module docstring)."""
    flags = [f for row in d["sensor"] for f in str(row).split(";") if f]
    out = {"settle_s": settle_s(name, d),
           "max_abs_beta_deg": float(np.max(np.abs(d["beta_deg"]))),
           "max_abs_dvt_mps": float(np.max(np.abs(d["vt_mps"] - 45.0))),
           "controller_flags": sum(f.split(":")[0] in STATE_FLAGS for f in flags),
           "ekf_flags": sum(f.split(":")[0] not in STATE_FLAGS for f in flags),
           "fallbacks": summary["fallbacks"]["total"],
           "estimation_rms": (summary.get("estimation") or {}).get("rms")}
    if name != "climb":
        out["max_abs_dh_m"] = float(np.max(np.abs(d["h_m"] - 1000.0)))
    return out


def _fly(mission):
    with tempfile.TemporaryDirectory() as tmp:
        res = fly(mission, tmp, plots=False)
        return read_log(Path(tmp) / "flight.csv"), res.summary


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="the JSON file to write")
    ap.add_argument("--seeds", type=int, default=5, help="realistic sensor seeds 0..N-1")
    ap.add_argument("--defaults", action="store_true",
                    help="fly the maneuvers on the controller's defaults (offset-free, "
                    "typical deviations vt 2.5 m/s, h 15 m...), not the paper's settings")
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    report = {"command": " ".join(["python", "tools/sensor_figures.py", *sys.argv[1:]]),
              "maneuvers": {}}
    for name in ("climb", "heading", "turn"):
        d, s = _fly(_mission(name, "ideal", defaults=args.defaults))
        ideal = flight_figures(name, d, s)
        real = []
        for seed in range(args.seeds):
            d, s = _fly(_mission(name, {"seed": seed}, defaults=args.defaults))
            real.append(flight_figures(name, d, s) | {"seed": seed})
            r = real[-1]
            print(f"{name} seed {seed}: settle {r['settle_s']:.1f} s (ideal "
                  f"{ideal['settle_s']:.1f}), beta {r['max_abs_beta_deg']:.2f} deg, dvt "
                  f"{r['max_abs_dvt_mps']:.3f} m/s, dh {r.get('max_abs_dh_m', float('nan')):.2f}"
                  f" m, flags {r['controller_flags']}/{r['ekf_flags']}", flush=True)
        report["maneuvers"][name] = {
            "ideal": ideal, "realistic": real,
            "settle_delta_s_max": max(abs(r["settle_s"] - ideal["settle_s"]) for r in real)}
    wind = []
    for seed in range(args.seeds):
        d, s = _fly(_mission("heading", {"seed": seed}, wind=[-5.657, -5.657, 0.0],
                             defaults=args.defaults))
        late = d["t_s"] >= 60.0
        err = np.hypot(d["est_wind_n_mps"] - d["wind_n_mps"],
                       d["est_wind_e_mps"] - d["wind_e_mps"])
        wind.append({"seed": seed, "max_wind_err_after_60_s_mps": float(np.max(err[late])),
                     "estimation_rms": s["estimation"]["rms"]})
        print(f"8 m/s wind seed {seed}: wind error after 60 s "
              f"{wind[-1]['max_wind_err_after_60_s_mps']:.3f} m/s", flush=True)
    report["wind_8mps"] = wind
    report["wall_s"] = time.perf_counter() - t0
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(report, indent=1))
    for name, m in report["maneuvers"].items():
        print(f"{name}: settle within {m['settle_delta_s_max']:.2f} s of ideal "
              f"({m['ideal']['settle_s']:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
