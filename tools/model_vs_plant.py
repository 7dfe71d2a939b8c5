"""Compare the model's accelerations with JSBSim's at states sampled over the envelope.

A thin wrapper around ``autopilot.apps.compare.core`` (part 1 of ``autopilot compare``):
the seeded envelope states (``sample_states``), the plant put at each with its engine
settled (``plant_derivatives``) and the median / p95 / max of |model - JSBSim| per
acceleration (``derivative_stats``), printed and written as JSON.  ``autopilot
compare`` runs this and its other five parts (0 and 2 to 5); this tool is the quick
look at part 1.

Usage::

    python tools/model_vs_plant.py [--n 200] [--seed 3] [--out model_vs_plant.json]
        [--off alpha_dot,propwash,...]   # switch model effects off to see their cost
"""

from __future__ import annotations

import argparse
import json
import sys

from autopilot.apps.compare import core
from autopilot.apps.compare.derivatives import derivative_stats, plant_derivatives, sample_states
from autopilot.apps.compare.names import RESPONSE_VT_MPS, TRIM_H_M
from autopilot.model import AircraftModel


def main(argv=None) -> int:
    """Run the envelope comparison; returns the exit code."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=200)
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--out", default="model_vs_plant.json")
    ap.add_argument("--off", default="", help="comma-separated ModelOptions to switch off "
                    f"(any of {', '.join(core.switchable_options())})")
    args = ap.parse_args(argv)
    from autopilot.plant import JSBSimPlant

    plant = JSBSimPlant()
    plant.reset(h_m=TRIM_H_M, vt_mps=RESPONSE_VT_MPS)
    X, U = sample_states(args.n, args.seed)
    acc, _ = plant_derivatives(plant, X, U)
    result = {"n": args.n, "seed": args.seed}
    result["full"] = derivative_stats(AircraftModel("c172p"), X, U, acc)["accelerations"]
    for name in filter(None, args.off.split(",")):
        result["without_" + name] = derivative_stats(
            AircraftModel("c172p", **{name: False}), X, U, acc)["accelerations"]
    for key, stats in result.items():
        if isinstance(stats, dict):
            print(key)
            for c, s in stats.items():
                print(f"  {c}: median {s['median']:.4f}  p95 {s['p95']:.4f}  max {s['max']:.4f}")
    with open(args.out, "w") as fh:
        json.dump(result, fh, indent=2)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
