"""Compare the model's accelerations with JSBSim's at states sampled over the envelope.

For each of N seeded samples (vt 30..65 m/s, alpha -4..12 deg, beta +-8 deg, bank
+-45 deg, flight-path angle +-5 deg, rates +-0.3 rad/s, h 200..3000 m, controls
uniform within ``autopilot.limits.U_MIN..U_MAX``) the plant is put at the state with
its engine settled (``C172Plant.set_state``) and JSBSim's body accelerations
(udot, vdot, wdot, pdot, qdot, rdot; alpha_dot converged, see plant) are compared
with ``C172Model.accelerations``.  Prints and writes median / p95 / max of the
absolute errors per component (JSON).

Usage::

    python tools/model_vs_plant.py [--n 200] [--seed 3] [--out model_vs_plant.json]
        [--off alpha_dot,propwash,...]   # switch model effects off to see their cost
"""

from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

from autopilot.limits import U_MAX, U_MIN
from autopilot.model import C172Model

COMPONENTS = ("udot", "vdot", "wdot", "pdot", "qdot", "rdot")


def sample_states(n: int, seed: int):
    """Seeded states and controls across the envelope, shapes (n, 12) and (n, 4)."""
    rng = np.random.default_rng(seed)
    d = math.radians
    X = np.zeros((n, 12))
    X[:, 0] = rng.uniform(30.0, 65.0, n)
    X[:, 1] = rng.uniform(d(-4.0), d(12.0), n)
    X[:, 2] = rng.uniform(d(-8.0), d(8.0), n)
    X[:, 3] = rng.uniform(d(-45.0), d(45.0), n)
    X[:, 4] = X[:, 1] + rng.uniform(d(-5.0), d(5.0), n)
    X[:, 5] = rng.uniform(0.0, 2.0 * math.pi, n)
    X[:, 6:9] = rng.uniform(-0.3, 0.3, (n, 3))
    X[:, 11] = rng.uniform(200.0, 3000.0, n)
    U = rng.uniform(U_MIN, U_MAX, (n, 4))
    return X, U


def plant_accelerations(X, U, settle_s=4.0):
    """JSBSim's accelerations at each (x, u), engine settled; shape (n, 6)."""
    from autopilot.plant import C172Plant

    plant = C172Plant()
    plant.reset(h_m=1000.0, vt_mps=45.0)
    out = np.zeros((X.shape[0], 6))
    for i in range(X.shape[0]):
        plant.set_state(X[i], U[i], settle_s=settle_s)
        out[i] = plant.accelerations()
    return out


def compare(model, X, U, A_plant) -> dict:
    """Median / p95 / max absolute error per component."""
    err = np.abs(model.accelerations(X, U)[:, :6] - A_plant)
    return {c: {"median": float(np.median(err[:, k])),
                "p95": float(np.percentile(err[:, k], 95)),
                "max": float(err[:, k].max())} for k, c in enumerate(COMPONENTS)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=200)
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--out", default="model_vs_plant.json")
    ap.add_argument("--off", default="", help="comma-separated ModelOptions to switch off")
    args = ap.parse_args(argv)
    X, U = sample_states(args.n, args.seed)
    A = plant_accelerations(X, U)
    result = {"n": args.n, "seed": args.seed, "units": "m/s^2 (udot..wdot), rad/s^2 (pdot..)"}
    result["full"] = compare(C172Model(), X, U, A)
    for name in filter(None, args.off.split(",")):
        result["without_" + name] = compare(C172Model(**{name: False}), X, U, A)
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
