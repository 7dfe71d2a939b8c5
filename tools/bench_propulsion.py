"""Benchmark: the compiled propulsion kernel, per aircraft.

Times, inside a compiled loop over the 200 seeded states of
tests/data/model_reference.npz, one call of
``autopilot.aircraft.propulsion.kernel.propulsion`` (force, moment and angular
momentum of every engine, and the per-engine outputs) on each aircraft's packed
block: its engines and the tables measured on the engine stand (from the cache, or
measured), every effect on.  The c172p is always timed; ``--aircraft`` adds others.

Usage::

    python tools/bench_propulsion.py                       # c172p; JSON on stdout
    python tools/bench_propulsion.py --aircraft 737 DHC6 --out runs/bench_propulsion.json

Figures are ns per call: the minimum and the median of ``--repeats`` timings of
``--calls`` calls, the aircraft's runs interleaved.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numba
import numpy as np

REF = Path(__file__).resolve().parent.parent / "tests" / "data" / "model_reference.npz"


def _kernel_loop():
    from autopilot.aircraft.propulsion.kernel import propulsion

    @numba.njit(error_model="numpy")   # as autopilot.core.jit compiles the model
    def loop(P, X, thtl, rho, a, calls, out):
        acc = 0.0
        n = X.shape[0]
        for k in range(calls):
            i = k % n
            r = propulsion(P, 0, X[i], thtl[i], rho[i], a[i], out)
            acc += r[0] + r[3] + r[4] + r[5] + r[6]
        return acc

    return loop


def _time_interleaved(cases: dict, calls: int, repeats: int) -> dict:
    """ns per call of each case: the runs alternate, so load on the machine hits all alike.

    Returns ``{name: {"min_ns", "median_ns"}}`` over ``repeats`` runs of ``calls`` calls.
    """
    times = {name: [] for name in cases}
    for _ in range(repeats):
        for name, (fn, args) in cases.items():
            t0 = time.perf_counter()
            fn(*args)
            times[name].append((time.perf_counter() - t0) / calls * 1e9)
    return {name: {"min_ns": float(np.min(v)), "median_ns": float(np.median(v))}
            for name, v in times.items()}


def _states():
    from autopilot.model.atmosphere import atmosphere

    ref = np.load(REF)
    X, thtl = np.ascontiguousarray(ref["X"]), np.ascontiguousarray(ref["U"][:, 0])
    rho = np.array([atmosphere(h)[0] for h in X[:, 11]])
    a = np.array([atmosphere(h)[3] for h in X[:, 11]])
    return X, thtl, rho, a


def bench(aircraft, calls: int, repeats: int, cache_root=None) -> dict:
    """ns per call of the kernel on the c172p and ``aircraft`` (see the module docstring)."""
    from autopilot.aircraft.propulsion.entry import load_propulsion
    from autopilot.aircraft.propulsion.layout import N_OUT

    X, thtl, rho, a = _states()
    loop = _kernel_loop()
    cases, engines = {}, {}
    for name in dict.fromkeys(["c172p", *aircraft]):
        prop = load_propulsion(name, cache_root=cache_root)
        out = np.zeros((prop.n_engines, N_OUT))
        cases[name] = (loop, (prop.pack((0.0, 0.0, 0.0)), X, thtl, rho, a, calls, out))
        engines[name] = prop.n_engines
    for fn, args in cases.values():
        fn(*args[:-2], 10, args[-1])                 # compile, warm up
    return {"calls": calls, "repeats": repeats, "engines": engines,
            "ns_per_call": _time_interleaved(cases, calls, repeats)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--aircraft", nargs="*", default=[],
                    help="aircraft to time besides the c172p (tables from the cache or "
                         "measured)")
    ap.add_argument("--calls", type=int, default=2_000_000)
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--cache-root", type=Path, default=None)
    ap.add_argument("--out", type=Path, default=None, help="write the JSON here too")
    args = ap.parse_args(argv)
    res = bench(args.aircraft, args.calls, args.repeats, args.cache_root)
    text = json.dumps(res, indent=2)
    print(text)
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
