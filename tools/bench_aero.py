"""Time the generated aero function against the hand-written c172p forces_moments.

Usage, from the repository root with the package installed (``pip install -e .``)::

    python tools/bench_aero.py                       # c172p; aero_bench.json in runs/
    python tools/bench_aero.py --aircraft c172p 737 --calls 200000 --out /tmp/bench

Each function is called ``--calls`` times from a compiled loop over a fixed set of
states spread over the c172p's envelope (airspeed 30..65 m/s, alpha, beta, rates,
surfaces), so both run as the model's kernels call them.  The figures, per call:

* ``handwritten``: ``autopilot.model.forces.forces_moments`` (the c172p's hand-written
  aero *and* its propulsion: rpm table, thrust, torque, propwash);
* ``handwritten_propulsion``: its ``propulsion`` alone (what the generated aero does
  not contain);
* ``generated`` per aircraft: ``autopilot.aircraft``'s generated ``forces_moments``
  (aero only; the propulsion outputs it reads are given);
* ``generated_plus_propulsion``: the generated c172p aero plus the hand-written
  propulsion, the like-for-like comparison with ``handwritten``.

Every case runs once per round, back to back, for ``--repeats`` rounds (after a
warm-up that compiles); the median and the minimum per call are reported, and the
ratio of the like-for-like pair.  Writes ``aero_bench.json`` and prints a table.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
from numba import njit

from autopilot.aircraft import load
from autopilot.model.atmosphere import atmosphere
from autopilot.model.c172 import C172Model
from autopilot.model.forces import forces_moments, propulsion


@njit(cache=False)
def _loop_handwritten(K, I, X, U, rho):
    acc = 0.0
    n = X.shape[0]
    for k in range(U.shape[0]):
        x = X[k % n]
        u = U[k % n]
        r = forces_moments(K, I, x, u[0], u[1], u[2], u[3], rho)
        acc += r[0] + r[7]
    return acc


@njit(cache=False)
def _loop_propulsion(K, I, X, U, rho):
    acc = 0.0
    n = X.shape[0]
    for k in range(U.shape[0]):
        x = X[k % n]
        ub = x[0] * np.cos(x[1]) * np.cos(x[2])
        r = propulsion(K, I, U[k % n, 0], ub, x[11], rho)
        acc += r[1]
    return acc


@njit(cache=False)
def _loop_generated(fn, K, X, U, atm, prop):
    acc = 0.0
    n = X.shape[0]
    for k in range(U.shape[0]):
        r = fn(K, X[k % n], U[k % n], atm, prop)
        acc += r[0] + r[7]
    return acc


@njit(cache=False)
def _loop_generated_prop(fn, K, X, U, atm, prop, KH, IH, rho):
    acc = 0.0
    n = X.shape[0]
    for k in range(U.shape[0]):
        x = X[k % n]
        ub = x[0] * np.cos(x[1]) * np.cos(x[2])
        pr = propulsion(KH, IH, U[k % n, 0], ub, x[11], rho)
        prop[0] = pr[3] / 0.3048
        r = fn(K, x, U[k % n], atm, prop)
        acc += r[0] + r[7] + pr[1]
    return acc


def states(n: int, seed: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """``n`` states and controls spread over the c172p's envelope."""
    rng = np.random.default_rng(seed)
    X = np.zeros((n, 12))
    X[:, 0] = rng.uniform(30.0, 65.0, n)
    X[:, 1] = np.radians(rng.uniform(-4.0, 12.0, n))
    X[:, 2] = np.radians(rng.uniform(-5.0, 5.0, n))
    X[:, 3] = np.radians(rng.uniform(-30.0, 30.0, n))
    X[:, 4] = np.radians(rng.uniform(-10.0, 15.0, n))
    X[:, 6:9] = rng.uniform(-0.3, 0.3, (n, 3))
    X[:, 11] = rng.uniform(500.0, 3000.0, n)
    U = np.column_stack([rng.uniform(0.2, 1.0, n), rng.uniform(-15.0, 15.0, n),
                         rng.uniform(-10.0, 10.0, n), rng.uniform(-10.0, 10.0, n)])
    return X, U


def _interleaved(cases: dict, repeats: int, calls: int) -> dict:
    """Per case: median and min ns per call over ``repeats`` rounds, each round
    running every case once back to back (the machine is shared: interleaving keeps
    a slow spell from falling on one case only)."""
    for fn, args in cases.values():
        fn(*args)                                # compile, warm up
    runs = {name: [] for name in cases}
    for _ in range(repeats):
        for name, (fn, args) in cases.items():
            t0 = time.perf_counter()
            fn(*args)
            runs[name].append((time.perf_counter() - t0) / calls * 1e9)
    return {name: {"median": float(np.median(v)), "min": float(np.min(v)),
                   "runs": [round(x, 2) for x in v]} for name, v in runs.items()}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--aircraft", nargs="+", default=["c172p"])
    ap.add_argument("--calls", type=int, default=50_000)
    ap.add_argument("--repeats", type=int, default=31)
    ap.add_argument("--out", type=Path, default=Path("runs"))
    args = ap.parse_args(argv)
    X, U = states(512)
    Ucalls = U[np.arange(args.calls) % len(U)]
    h = 1000.0
    atm = atmosphere(h)
    X[:, 11] = h
    rho = atm[0]
    hw = C172Model()
    cases = {"handwritten": (_loop_handwritten, (hw.K, hw.I, X, Ucalls, rho)),
             "handwritten_propulsion": (_loop_propulsion, (hw.K, hw.I, X, Ucalls, rho))}
    for name in args.aircraft:
        c = load(name).compile()
        prop = np.zeros(max(1, c.n_prop))
        cases[f"generated_{name}"] = (_loop_generated, (c.forces_moments, c.K, X, Ucalls,
                                                        atm, prop))
        if name == "c172p":
            cases["generated_plus_propulsion_c172p"] = (
                _loop_generated_prop, (c.forces_moments, c.K, X, Ucalls, atm, prop.copy(),
                                       hw.K, hw.I, rho))
    timing = _interleaved(cases, args.repeats, args.calls)
    res = {"calls": args.calls, "repeats": args.repeats, "states": len(X),
           "h_m": h, "python": sys.version.split()[0], "ns_per_call": timing}
    ns = {k: v["median"] for k, v in timing.items()}
    hw_aero = ns["handwritten"] - ns["handwritten_propulsion"]
    res["handwritten_aero_only_estimate"] = hw_aero
    if "generated_c172p" in ns:
        res["ratio_generated_plus_propulsion_to_handwritten"] = (
            ns["generated_plus_propulsion_c172p"] / ns["handwritten"])
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "aero_bench.json"
    path.write_text(json.dumps(res, indent=2) + "\n")
    for k, v in timing.items():
        print(f"{k:36s} median {v['median']:8.1f}  min {v['min']:8.1f} ns/call")
    for k in ("handwritten_aero_only_estimate",
              "ratio_generated_plus_propulsion_to_handwritten"):
        if k in res:
            print(f"{k:46s} {res[k]:.3f}")
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
