"""Benchmark: the generic propulsion kernel against the hand-written c172p propeller.

Times, inside compiled loops over the 200 seeded states of
tests/data/model_reference.npz, one call of

* ``legacy``: ``autopilot.model.forces.propulsion`` plus the propeller terms of
  ``forces_moments`` (P-factor shift, thrust moment, reaction torque, h_eng), as the
  hand-written c172p model computes them;
* ``generic``: ``autopilot.aircraft.propulsion_kernel.propulsion`` on the same
  c172p data (its committed rpm table, the hand-written model's switches), and on
  the c172p with every effect on, and on other aircraft (tables from the cache).

Usage::

    python tools/bench_propulsion.py                       # c172p; JSON on stdout
    python tools/bench_propulsion.py --aircraft 737 DHC6 --out runs/bench_propulsion.json

Figures are ns per call: the median of ``--repeats`` timings of ``--calls`` calls.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numba
import numpy as np

REF = Path(__file__).resolve().parent.parent / "tests" / "data" / "model_reference.npz"


def _legacy_kernel():
    from autopilot.model import forces
    from autopilot.model.layout import IXX_PROP, K_ENGINE, K_GYRO, K_TORQUE, KPF, SENSE, TY, TZ

    propulsion = forces.propulsion

    @numba.njit(error_model="numpy")   # as autopilot.model.jit compiles the model
    def legacy(K, I, x, thtl, rho):
        vt, alpha, beta = x[0], x[1], x[2]
        ca, sa, cb, sb = math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)
        ub, vb, wb = vt * ca * cb, vt * sb, vt * sa * cb
        omega, thrust, power, v_ind = propulsion(K, I, thtl, ub, x[11], rho)
        tang = math.sqrt(vb * vb + wb * wb)
        vax = ub + v_ind
        ang_per_tang = math.atan2(tang, vax) / tang if tang > 1e-9 else 1.0 / vax
        dy = K[KPF] * ang_per_tang * wb
        dz = -K[KPF] * ang_per_tang * vb
        lp = -K[SENSE] * K[K_TORQUE] * power / omega
        mp = (K[TZ] + dz) * thrust
        np_ = -(K[TY] + dy) * thrust
        h_eng = -K[SENSE] * K[K_GYRO] * K[IXX_PROP] * omega * K[K_ENGINE]
        return thrust + lp + mp + np_ + h_eng

    @numba.njit(error_model="numpy")   # as autopilot.model.jit compiles the model
    def loop(K, I, X, thtl, rho, calls):
        acc = 0.0
        n = X.shape[0]
        for k in range(calls):
            i = k % n
            acc += legacy(K, I, X[i], thtl[i], rho[i])
        return acc

    return loop


def _generic_kernel():
    from autopilot.aircraft.propulsion_kernel import propulsion

    @numba.njit(error_model="numpy")   # as autopilot.model.jit compiles the model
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
    """ns per call of the legacy and generic kernels (see the module docstring)."""
    from autopilot.aircraft.propulsion import load_propulsion, locate
    from autopilot.aircraft.propulsion_layout import N_OUT, PropulsionOptions, pack
    from autopilot.aircraft.propulsion_tables import EngineTable
    from autopilot.aircraft.propulsion_xml import read_propulsion
    from autopilot.model import C172Model
    from autopilot.model.c172 import load_data

    X, thtl, rho, a = _states()
    legacy, generic = _legacy_kernel(), _generic_kernel()
    model = C172Model()
    raw = load_data()
    en = raw["engine"]
    table = EngineTable("axial_mps", np.array(en["h_m"]), np.array(en["u_mps"]),
                        np.array(en["thtl"]), rpm=np.array(en["rpm"]))
    spec = read_propulsion(*locate("c172p"))
    cg = raw["airframe"]["cg_m"]["value"]
    out1 = np.zeros((1, N_OUT))
    same = pack(spec.engines, [table], cg, PropulsionOptions(rotation_inflow=False,
                                                             tip_mach=False))
    full = pack(spec.engines, [table], cg)
    cases = {"c172p legacy": (legacy, (model.K, model.I, X, thtl, rho, calls)),
             "c172p generic, same effects": (generic, (same, X, thtl, rho, a, calls, out1)),
             "c172p generic, all effects": (generic, (full, X, thtl, rho, a, calls, out1))}
    engines = {}
    for name in aircraft:
        prop = load_propulsion(name, cache_root=cache_root)
        out = np.zeros((prop.n_engines, N_OUT))
        cases[f"{name} generic"] = (generic, (prop.pack((0.0, 0.0, 0.0)), X, thtl, rho, a,
                                              calls, out))
        engines[name] = prop.n_engines
    for fn, args in cases.values():
        fn(*args[:-2], 10, args[-1]) if fn is generic else fn(*args[:-1], 10)  # compile
    res = {"calls": calls, "repeats": repeats, "engines": engines,
           "ns_per_call": _time_interleaved(cases, calls, repeats)}
    ns = res["ns_per_call"]
    res["ratio_same_over_legacy"] = {
        k: ns["c172p generic, same effects"][k] / ns["c172p legacy"][k]
        for k in ("min_ns", "median_ns")}
    return res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--aircraft", nargs="*", default=[],
                    help="other aircraft to time (tables from the cache or measured)")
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
