"""Measure aircraft engines on the JSBSim test stand and report the figures (JSON).

For each aircraft: its engines and thrusters as read from the XML, the stand's
identification (wall-clock seconds, points, simulated steps, restarts, points where
an engine cannot run, the lag fits), and with ``--check`` the model against JSBSim at
live steady states (``autopilot.apps.compare.propulsion``: trims, throttle +-0.2,
body rates) and the stand's lag against a free-flight throttle step.  docs/propulsion.md
quotes these figures.

Usage::

    python tools/identify_propulsion.py c182 737             # cached tables if present
    python tools/identify_propulsion.py --fresh --check --out runs/propulsion.json
    python tools/identify_propulsion.py --cache-root /tmp/stand   # another cache folder

Without names: the aircraft of ``autopilot.apps.compare.propulsion.CHECK_POINTS``
(c172p, c182, pa28, J3Cub, t6texan2, 737, DHC6), each measured with the mixture law it
is checked with.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from pathlib import Path


def figures(name: str, fresh: bool, check: bool, cache_root=None) -> dict:
    """The report of one aircraft (see the module docstring)."""
    from autopilot.aircraft.propulsion.entry import load_propulsion, locate
    from autopilot.aircraft.propulsion.stand import default_recipe
    from autopilot.aircraft.propulsion.xml import read_propulsion
    from autopilot.apps.compare.propulsion import (
        CHECK_POINTS,
        compare_live,
        lag_stand_and_live,
        summarize,
    )

    gain, points = CHECK_POINTS.get(name, (1.0, ()))
    recipe = dataclasses.replace(default_recipe(read_propulsion(*locate(name))),
                                 mixture_gain=gain)
    t0 = time.perf_counter()
    prop = load_propulsion(name, recipe=recipe, use_cache=not fresh, cache_root=cache_root)
    meta = prop.tables.meta
    out = {"engines": prop.describe(), "load_s": round(time.perf_counter() - t0, 3),
           "identify_s": round(meta["seconds"], 3), "mixture": meta["mixture"],
           "advance": meta["advance"], "tau_s": round(prop.tau_s, 3)}
    for key in ("points", "steps", "restarts", "dead", "unconverged"):
        out[key] = meta[key]
    if check and points:
        comps = compare_live(prop, points, gain)
        out["check_points"] = [list(p) for p in points]
        out["worst_errors"] = {k: round(v, 5) for k, v in summarize(comps).items()}
        out["comparisons"] = [{"tag": c.tag, "thtl": round(c.thtl, 4),
                               "errors": {k: round(v, 5) for k, v in c.errors().items()},
                               "thrust_n": [round(float(v), 1) for v in c.jsbsim["thrust_n"]]}
                              for c in comps]
        lag = lag_stand_and_live(prop, *points[0], gain)
        out["lag_at_trim"] = {"thtl": round(lag["thtl"], 4),
                              "stand_up_down_s": [round(v, 3) for v in lag["stand"]],
                              "live_up_down_s": [round(v, 3) for v in lag["live"]]}
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("aircraft", nargs="*", help="wheel model names or aircraft folders")
    ap.add_argument("--fresh", action="store_true", help="measure again (refresh the cache)")
    ap.add_argument("--check", action="store_true",
                    help="also compare with JSBSim at live steady states")
    ap.add_argument("--cache-root", type=Path, default=None)
    ap.add_argument("--out", type=Path, default=None, help="write the JSON here too")
    args = ap.parse_args(argv)
    from autopilot.apps.compare.propulsion import CHECK_POINTS
    from autopilot.core.errors import AutopilotError

    names = args.aircraft or list(CHECK_POINTS)
    try:
        report = {name: figures(name, args.fresh, args.check, args.cache_root)
                  for name in names}
    except AutopilotError as exc:
        print(f"identify_propulsion: {exc}", file=sys.stderr)
        return 2
    text = json.dumps(report, indent=1)
    print(text)
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
