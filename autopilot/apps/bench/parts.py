"""The bench's parts: paper settings, real-time factor, horizon growth, profile."""

from __future__ import annotations

import cProfile
import pstats
from pathlib import Path

from autopilot.apps.bench.measure import (
    FORMS,
    PAPER_SETTINGS,
    fit_exponent,
    fly_in_process,
    fly_subprocess,
    qp_size,
    stats,
    step_figures,
)


def part_paper(missions, work: Path, stop_after_s) -> dict:
    """Part 1: per-step time at the paper's settings over each mission."""
    out = {}
    for path in missions:
        run = fly_in_process(path, work / f"paper-{path.stem}", stop_after_s=stop_after_s,
                             **PAPER_SETTINGS)
        out[path.stem] = step_figures(run) | {"mission_file": str(path),
                                              "qp_size": qp_size(run["controller"])}
    return out


def part_realtime(missions, work: Path) -> dict:
    """Part 2: real-time factor of the whole ``autopilot fly`` process and its loop."""
    return {p.stem: fly_subprocess(p, work / f"process-{p.stem}") | {"mission_file": str(p)}
            for p in missions}


def part_horizon(horizons, work: Path, mission: Path, seconds: float) -> dict:
    """Part 3 (and 4's data): step and OSQP time vs hp for both QP forms."""
    runs = {}
    for form in FORMS:
        runs[form] = []
        for hp in horizons:
            run = fly_in_process(mission, work / f"sweep-{form}-hp{hp}", stop_after_s=seconds,
                                 **(PAPER_SETTINGS | {"hp": hp, "hc": hp - 3,
                                                      "qp_form": form}))
            fig = step_figures(run)
            runs[form].append({"hp": hp, "hc": hp - 3, "steps": fig["steps"],
                               "status": fig["status"], "fallbacks": fig["fallbacks"],
                               "mpc_ms": fig["mpc_ms"], "iterations": fig["iterations"],
                               "split_ms": fig["split_ms"],
                               "osqp_iter_per_step": fig["osqp_iter_per_step"],
                               "osqp_ms_per_iteration": (
                                   sum(r["t_qp_ms"] for r in run["rows"])
                                   / max(1, sum(r["qp_iter_total"] for r in run["rows"]))),
                               "qp_size": qp_size(run["controller"])})
    exps = {}
    for form, rs in runs.items():
        hp = [r["hp"] for r in rs]
        exps[form] = {
            "step": fit_exponent(hp, [r["mpc_ms"]["median"] for r in rs]),
            "qp": fit_exponent(hp, [r["split_ms"]["qp"]["median"] for r in rs]),
            "condense": fit_exponent(hp, [r["split_ms"]["condense"]["median"] for r in rs]),
            "rollout_linearize": fit_exponent(hp, [
                r["split_ms"]["rollout"]["median"] + r["split_ms"]["linearize"]["median"]
                for r in rs])}
    import yaml

    aircraft = (yaml.safe_load(Path(mission).read_text()) or {}).get("aircraft", "c172p")
    return {"what": (f"{mission.stem}'s first {seconds:g} s, JSBSim {aircraft} in the loop "
                     "through "
                     "autopilot.flight.fly (no turbulence: deterministic), paper settings "
                     "except hp and hc = hp - 3, for each QP form"),
            "mission_file": str(mission), "seconds": seconds, "runs": runs,
            "exponent": exps}


def part_profile(mission: Path, work: Path, seconds: float, top: int = 18) -> dict:
    """Part 4: cProfile of the controller steps of a short closed loop."""
    prof = cProfile.Profile()
    run = fly_in_process(mission, work / "profile", stop_after_s=seconds, profiler=prof,
                         **PAPER_SETTINGS)
    n = max(1, len(run["rows"]))
    st = pstats.Stats(prof)
    entries = []
    for (file, line, func), (_cc, nc, tt, ct, _callers) in st.stats.items():
        where = f"{Path(file).name}:{line}({func})" if line else func
        entries.append({"function": where, "calls_per_step": nc / n,
                        "tottime_ms_per_step": tt * 1e3 / n,
                        "cumtime_ms_per_step": ct * 1e3 / n})
    by_tot = sorted(entries, key=lambda e: -e["tottime_ms_per_step"])[:top]
    wanted = ("step", "_linearize", "rollout", "_rollout", "jacobians", "_jacobians",
              "affine_terms", "discretize", "free_response", "solve", "_solve", "shift")
    key_funcs = sorted((e for e in entries
                        if e["function"].split("(")[-1].rstrip(")") in wanted
                        and ("mpc" in e["function"] or "c172" in e["function"]
                             or "inlmpc" in e["function"] or "qp.py" in e["function"]
                             or "linearize" in e["function"])),
                       key=lambda e: -e["cumtime_ms_per_step"])
    osqp_native = [e for e in entries if "osqp" in e["function"].lower()
                   and e["function"].startswith("<")]
    return {"what": f"cProfile of INLMPC.step over {mission.stem}'s first {seconds:g} s "
                    "(JSBSim in the loop, paper settings); per-step averages; profiling "
                    "inflates Python-level code",
            "steps": n, "step_ms_profiled": stats(run["mpc_ms"]),
            "top_by_tottime": by_tot, "key_functions": key_funcs,
            "osqp_native": sorted(osqp_native, key=lambda e: -e["tottime_ms_per_step"])[:6]}


# ---------------------------------------------------------------------------------
# the whole bench
# ---------------------------------------------------------------------------------

