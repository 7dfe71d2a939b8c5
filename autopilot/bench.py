"""Benchmarks of the controller (issue 7): step time, real-time factor, horizon growth.

``autopilot bench`` (or ``python tools/bench.py``) measures, with JSBSim's c172p in
the loop through the project's own flight runner (:func:`autopilot.flight.fly`):

1. **paper** -- per-step time at the paper's settings (dT 0.5 s, hp 20, hc 17,
   maxIter 3) over each mission, flown in-process with a recorder around the
   controller: median / p95 / max of ``mpc_ms`` (the runner's wall time of a whole
   controller step, all iterations), iterations per step, the split into rollout,
   linearize+discretize, condense (QP build) and QP solve, and OSQP iterations per
   step.
2. **realtime** -- each mission's real-time factor: simulated seconds over the wall
   seconds of the whole ``autopilot fly MISSION --no-plots --quiet`` process
   (a subprocess, start-up included), and over the runner's loop alone (the
   ``wall_s`` the runner writes to ``summary.json``).
3. **horizon** -- the same closed loop (the climb's first 60 s, JSBSim in the loop,
   deterministic: no turbulence) at hp = 10, 20, 40, 80 with hc = hp - 3, for the
   condensed and the sparse QP; median step time and the fitted exponent
   (log-log least squares of median time vs hp) of the whole step and of the QP
   solve alone; OSQP's solve time, iterations and problem size per form.
4. **profile** -- cProfile of the controller steps of the climb's first 20 s: where
   the time of a step goes, per function (profiling inflates Python-heavy code, so
   the unprofiled split of part 1 is the measurement; this is the attribution).

The machine (CPU model, cores, Python / numpy / scipy / osqp / jsbsim versions), the
load average before and after, the CPU time against wall time of every run (a ratio
well below 1 means the run waited for a CPU other work held) and the command line go
into the JSON.  Nothing here asserts a time; the figures are reported.
"""

from __future__ import annotations

import argparse
import cProfile
import dataclasses
import json
import math
import os
import platform
import pstats
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from autopilot.errors import AutopilotError

REPO_ROOT = Path(__file__).resolve().parents[1]
MISSIONS_DIR = REPO_ROOT / "missions"
PAPER_SETTINGS = {"dt_s": 0.5, "hp": 20, "hc": 17, "max_iter": 3}
DEFAULT_MISSIONS = ("climb", "heading", "turn")
DEFAULT_HORIZONS = (10, 20, 40, 80)
QUICK_MISSIONS = ("climb",)
QUICK_HORIZONS = (10, 20)
QUICK_SECONDS = 60.0
SWEEP_MISSION = "climb"
SWEEP_SECONDS = 60.0
PROFILE_SECONDS = 20.0
FORMS = ("condensed", "sparse")
SPLIT_KEYS = ("t_rollout_ms", "t_linearize_ms", "t_condense_ms", "t_qp_ms")


# ---------------------------------------------------------------------------------
# measuring
# ---------------------------------------------------------------------------------

class StepRecorder:
    """Wraps a controller and keeps each step's diagnostics (the flight runner's view).

    Parameters
    ----------
    inner : object
        The controller (``step(x, u_prev, target) -> (u, diag)``).
    profiler : cProfile.Profile, optional
        When given, enabled only inside ``inner.step``.
    """

    def __init__(self, inner, profiler: cProfile.Profile | None = None):
        self.inner = inner
        self.profiler = profiler
        self.rows: list[dict] = []

    def prepare(self, x, u_prev, target):
        """Forward the controller's pre-flight preparation (not a step: not recorded)."""
        prepare = getattr(self.inner, "prepare", None)
        return prepare(x, u_prev, target) if prepare is not None else None

    def step(self, x, u_prev, target):
        """Forward to the wrapped controller and record its diagnostics."""
        if self.profiler is not None:
            self.profiler.enable()
        try:
            u, diag = self.inner.step(x, u_prev, target)
        finally:
            if self.profiler is not None:
                self.profiler.disable()
        row = {k: float(getattr(diag, k)) for k in SPLIT_KEYS + ("t_total_ms",)}
        row.update(iterations=int(diag.iterations), qp_iter_total=int(diag.qp_iter_total),
                   qp_iters=[int(k) for k in diag.qp_iters],
                   fallback=bool(diag.fallback), qp_status=str(diag.qp_status))
        self.rows.append(row)
        return u, diag


def stats(values) -> dict:
    """Median, p95, max and mean of a sample (NaN for an empty one)."""
    import numpy as np

    a = np.asarray(values, dtype=float)
    if a.size == 0:
        return {"median": math.nan, "p95": math.nan, "max": math.nan, "mean": math.nan}
    return {"median": float(np.median(a)), "p95": float(np.percentile(a, 95)),
            "max": float(np.max(a)), "mean": float(np.mean(a))}


def fit_exponent(x, y) -> float:
    """Slope of the least-squares line through (log x, log y): y ~ x**slope."""
    import numpy as np

    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.size < 2 or np.any(x <= 0) or np.any(y <= 0):
        return math.nan
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])


def loadavg() -> list[float]:
    """``os.getloadavg()`` (1, 5, 15 min) as a list."""
    return [round(v, 2) for v in os.getloadavg()]


def code_version() -> dict:
    """The commit the bench ran on and the files of the package changed since it."""
    def git(*args):
        try:
            return subprocess.run(["git", *args], cwd=REPO_ROOT, capture_output=True,
                                  text=True, timeout=10).stdout.strip()
        except (OSError, subprocess.SubprocessError):
            return ""
    changed = [ln[3:] for ln in git("status", "--porcelain", "--", "autopilot").splitlines()]
    return {"commit": git("rev-parse", "HEAD") or "unknown", "changed_files": changed}


def machine_info() -> dict:
    """CPU model, cores and the versions that decide the timings."""
    import numpy as np
    import osqp
    import scipy

    cpu = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        import jsbsim

        jsbsim_version = getattr(jsbsim, "__version__", "unknown")
    except ImportError:
        jsbsim_version = "missing"
    affinity = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None
    try:  # the BLAS numpy uses: its threads contend with other work on 2 cores
        blas = np.show_config(mode="dicts")["Build Dependencies"]["blas"]
        blas = f"{blas.get('name')} {blas.get('version')}"
    except Exception:  # numpy < 1.26 or a different layout: not essential
        blas = "unknown"
    threads = {k: os.environ[k] for k in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS",
                                          "MKL_NUM_THREADS") if k in os.environ}
    return {"cpu": cpu, "blas": blas, "blas_thread_env": threads, "cores": os.cpu_count(),
            "cores_usable": affinity,
            "platform": platform.platform(), "python": platform.python_version(),
            "numpy": np.__version__, "scipy": scipy.__version__,
            "osqp": getattr(osqp, "__version__", "unknown"), "jsbsim": jsbsim_version}


# ---------------------------------------------------------------------------------
# missions
# ---------------------------------------------------------------------------------

def resolve_mission(spec: str) -> Path:
    """A mission name (``climb``: missions/climb.yaml) or a path to a mission file."""
    p = Path(spec)
    if p.suffix in (".yaml", ".yml") and p.is_file():
        return p.resolve()
    named = MISSIONS_DIR / f"{spec}.yaml"
    if named.is_file():
        return named
    known = ", ".join(sorted(q.stem for q in MISSIONS_DIR.glob("*.yaml")))
    raise AutopilotError(f"--missions: no mission {spec!r}; allowed: {known} or a path "
                         "to a mission YAML file")


def parse_missions(text: str) -> list[Path]:
    """``"climb,heading"`` -> mission files; at least one, no duplicates."""
    names = [t.strip() for t in (text or "").split(",") if t.strip()]
    if not names:
        raise AutopilotError(f"--missions {text!r}: allowed a comma-separated list of "
                             "mission names or files, e.g. climb,heading,turn")
    paths = [resolve_mission(n) for n in names]
    if len(set(paths)) != len(paths):
        raise AutopilotError(f"--missions {text!r}: a mission is listed twice")
    return paths


def parse_horizons(text: str) -> list[int]:
    """``"10,20,40,80"`` -> sorted prediction horizons, each an integer 4..400."""
    try:
        hps = sorted({int(t) for t in (text or "").split(",") if t.strip()})
    except ValueError:
        hps = []
    if not hps or any(not 4 <= h <= 400 for h in hps):
        raise AutopilotError(f"--horizons {text!r}: allowed comma-separated integers "
                             "4..400 (hc = hp - 3), e.g. 10,20,40,80")
    return hps


def truncated_mission(path: Path, seconds: float, out_dir: Path) -> Path:
    """A copy of a mission file whose first leg lasts ``seconds`` and ends there.

    Used by ``--quick`` so that even the subprocess flies a short mission.  The
    mission keeps its name, initial condition, settings, bounds and first leg's set
    points and weights; only that leg's end is replaced and later legs dropped.
    """
    import yaml

    raw = yaml.safe_load(Path(path).read_text())
    leg = dict(raw["legs"][0])
    leg["end"] = {"duration_s": float(seconds)}
    raw["legs"] = [leg]
    out_dir.mkdir(parents=True, exist_ok=True)
    out = out_dir / f"{Path(path).stem}-first{int(seconds)}s.yaml"
    out.write_text(yaml.safe_dump(raw, sort_keys=False))
    return out


def _mission_with(path: Path, **overrides):
    """The mission of a file with controller settings replaced (validated)."""
    from autopilot.mission import load_mission

    mission = load_mission(str(path))
    if overrides:
        settings = dataclasses.replace(mission.settings, **overrides)
        mission = dataclasses.replace(mission, settings=settings)
    return mission


def fly_in_process(path: Path, out_dir: Path, *, stop_after_s: float | None = None,
                   profiler: cProfile.Profile | None = None, **overrides) -> dict:
    """Fly a mission with the flight runner in this process; record every step.

    Returns
    -------
    dict
        ``rows`` (the recorder's per-step diagnostics), ``mpc_ms`` (the runner's
        per-step wall time from flight.csv), ``summary``, ``sim_s``, ``loop_wall_s``,
        ``loop_cpu_s``, ``controller`` (the INLMPC).
    """
    import numpy as np

    from autopilot.flight import fly, make_controller
    from autopilot.flightlog import read_log

    mission = _mission_with(path, **overrides)
    ctrl = make_controller(mission.settings)
    rec = StepRecorder(ctrl, profiler)
    cpu0 = time.process_time()
    result = fly(mission, out_dir, controller=rec, plots=False, stop_after_s=stop_after_s)
    cpu_s = time.process_time() - cpu0
    log = read_log(out_dir / "flight.csv")
    steps = len(rec.rows)
    sim_s = steps * mission.settings.dt_s
    return {"rows": rec.rows, "mpc_ms": np.asarray(log["mpc_ms"], dtype=float),
            "summary": result.summary, "status": result.status, "sim_s": sim_s,
            "loop_wall_s": result.wall_s, "loop_cpu_s": cpu_s, "controller": ctrl,
            "settings": mission.settings}


def autopilot_command() -> list[str]:
    """How to start ``autopilot``: the console script beside this Python, else -m."""
    script = Path(sys.executable).with_name("autopilot")
    if script.is_file() and os.access(script, os.X_OK):
        return [str(script)]
    return [sys.executable, "-m", "autopilot.cli"]


def fly_subprocess(path: Path, out_dir: Path) -> dict:
    """Time the whole ``autopilot fly MISSION --no-plots --quiet`` process."""
    cmd = autopilot_command() + ["fly", str(path), "--no-plots", "--quiet",
                                 "--out", str(out_dir)]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode not in (0, 3):
        raise AutopilotError(f"'{' '.join(cmd)}' failed (exit {proc.returncode}): "
                             f"{proc.stderr.strip().splitlines()[-1:] or ''}")
    summary = json.loads((out_dir / "summary.json").read_text())
    sim_s = float(summary.get("t_end_s") or 0.0)
    loop_wall = float(summary.get("wall_s") or math.nan)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return {"command": cmd, "exit_code": proc.returncode, "status": summary.get("status"),
            "sim_s": sim_s, "process_wall_s": wall, "process_cpu_s": cpu,
            "loop_wall_s": loop_wall, "rtf_process": sim_s / wall,
            "rtf_loop": sim_s / loop_wall if loop_wall > 0 else math.nan,
            "startup_and_exit_s": wall - loop_wall, "steps": summary.get("steps")}


# ---------------------------------------------------------------------------------
# the four parts
# ---------------------------------------------------------------------------------

def step_figures(run: dict) -> dict:
    """The per-step figures of one in-process flight."""
    import numpy as np

    rows = run["rows"]
    col = lambda k: [r[k] for r in rows]  # noqa: E731
    out = {"steps": len(rows), "sim_s": run["sim_s"], "status": run["status"],
           "mpc_ms": stats(run["mpc_ms"]), "controller_total_ms": stats(col("t_total_ms")),
           "iterations": stats(col("iterations")),
           "iterations_histogram": {str(k): int(v) for k, v in zip(
               *np.unique(col("iterations"), return_counts=True), strict=True)},
           "osqp_iter_per_step": stats(col("qp_iter_total")),
           "fallbacks": int(sum(col("fallback"))),
           # the first step sets OSQP up and starts from a held plan: often the max
           "first_step_ms": float(run["mpc_ms"][0]) if len(run["mpc_ms"]) else math.nan,
           "max_at_step": int(np.argmax(run["mpc_ms"])) if len(run["mpc_ms"]) else -1,
           "mpc_ms_after_first": stats(run["mpc_ms"][1:]),
           "loop_wall_s": run["loop_wall_s"], "loop_cpu_s": run["loop_cpu_s"],
           "rtf_loop": run["sim_s"] / run["loop_wall_s"]}
    out["split_ms"] = {k[2:-3]: stats(col(k)) for k in SPLIT_KEYS}
    other = [r["t_total_ms"] - sum(r[k] for k in SPLIT_KEYS) for r in rows]
    out["split_ms"]["other"] = stats(other)
    tot = sum(r["t_total_ms"] for r in rows)
    out["split_share"] = {k[2:-3]: sum(r[k] for r in rows) / tot for k in SPLIT_KEYS}
    out["split_share"]["other"] = sum(other) / tot
    return out


def qp_size(ctrl) -> dict:
    """Problem size of the controller's (largest) OSQP instance."""
    sizes = [{"variables": int(q.nz), "constraints": int(q.n_rows), "nnz_P": int(q.P.nnz),
              "nnz_A": int(q.A.nnz)} for q in ctrl._qp.values()]
    return max(sizes, key=lambda d: d["nnz_P"] + d["nnz_A"]) if sizes else {}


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
    return {"what": (f"{mission.stem}'s first {seconds:g} s, JSBSim c172p in the loop through "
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

def run_bench(out_dir, *, missions=None, horizons=None, quick: bool = False,
              profile: bool | None = None, argv=None, log=None) -> dict:
    """Run every part and write ``out_dir/bench.json``; returns the report.

    Parameters
    ----------
    out_dir : str or Path
        Where ``bench.json`` goes (created).  The flights go to a temporary directory.
    missions : list of Path, optional
        Missions of parts 1-2 (default climb, heading, turn; ``quick``: climb).
    horizons : list of int, optional
        hp values of part 3 (default 10, 20, 40, 80; ``quick``: 10, 20).
    quick : bool
        A smoke run: every mission cut to its first 60 s, no profile by default.
    profile : bool, optional
        Run part 4 (default: not ``quick``).
    argv : list of str, optional
        The command line to record (default ``sys.argv``).
    log : callable, optional
        Progress messages (``log(str)``), e.g. ``print`` to stderr.
    """
    out_dir = Path(out_dir)
    if out_dir.exists() and not out_dir.is_dir():
        raise AutopilotError(f"--out {out_dir}: exists and is not a directory")
    out_dir.mkdir(parents=True, exist_ok=True)
    say = log or (lambda msg: None)
    missions = list(missions) if missions else [
        resolve_mission(m) for m in (QUICK_MISSIONS if quick else DEFAULT_MISSIONS)]
    horizons = list(horizons) if horizons else list(QUICK_HORIZONS if quick
                                                     else DEFAULT_HORIZONS)
    profile = (not quick) if profile is None else profile
    report = {"issue": 7, "command": list(sys.argv if argv is None else argv),
              "quick": quick, "cwd": os.getcwd(), "machine": machine_info(),
              "code": code_version(),
              "started": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
              "paper_settings": PAPER_SETTINGS, "loadavg_before": loadavg()}
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="autopilot-bench-") as tmp:
        work = Path(tmp)
        if quick:
            missions = [truncated_mission(p, QUICK_SECONDS, work / "missions")
                        for p in missions]
        report["missions"] = [str(p) for p in missions]
        parts_load = {}
        say(f"bench: paper settings over {', '.join(p.stem for p in missions)} (in-process)")
        report["paper"] = part_paper(missions, work, None)
        parts_load["paper"] = loadavg()
        say("bench: real-time factor of the 'autopilot fly' process")
        report["realtime"] = part_realtime(missions, work)
        parts_load["realtime"] = loadavg()
        sweep = resolve_mission(SWEEP_MISSION)
        seconds = min(SWEEP_SECONDS, QUICK_SECONDS) if quick else SWEEP_SECONDS
        say(f"bench: horizons {horizons} x {FORMS}")
        report["horizon"] = part_horizon(horizons, work, sweep, seconds)
        parts_load["horizon"] = loadavg()
        if profile:
            say("bench: profile")
            report["profile"] = part_profile(sweep, work, PROFILE_SECONDS)
            parts_load["profile"] = loadavg()
    report["loadavg_after_each_part"] = parts_load
    report["loadavg_after"] = loadavg()
    report["bench_wall_s"] = time.perf_counter() - t0
    cores = report["machine"]["cores_usable"] or report["machine"]["cores"] or 1
    peak = max([report["loadavg_before"][0], report["loadavg_after"][0]]
               + [v[0] for v in parts_load.values()])
    others = max(0.0, peak - 1.0)  # the bench itself keeps about one CPU busy
    report["load_note"] = (
        f"1-min load up to {peak:.2f} on {cores} cores, about {others:.1f} of it besides "
        "the bench: " + ("other work was present and competed for the CPUs; the times are "
                         "upper bounds" if others >= 0.5 else "the machine was mostly free"))
    from autopilot.flightlog import write_json_atomic

    write_json_atomic(out_dir / "bench.json", report)
    return report


# ---------------------------------------------------------------------------------
# the table
# ---------------------------------------------------------------------------------

def _f(v, fmt=".1f"):
    return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) else format(v, fmt)


def format_table(r: dict) -> str:
    """The printed summary of a bench report."""
    import numpy as np

    m = r["machine"]
    lines = [f"machine: {m['cpu']}, {m['cores']} cores; python {m['python']}, numpy "
             f"{m['numpy']} ({m.get('blas', '?')}, threads env {m.get('blas_thread_env')}), "
             f"scipy {m['scipy']}, osqp {m['osqp']}, jsbsim {m['jsbsim']}",
             f"load average before {r['loadavg_before']} after {r['loadavg_after']}: "
             f"{r['load_note']}", "",
             "1. per step at the paper's settings (dT 0.5, hp 20, hc 17, maxIter 3), ms"]
    head = (f"{'mission':<16}{'steps':>6}  {'mpc_ms med/p95/max':>20}  {'iters':>9}  "
            f"{'rollout':>11} {'lin+disc':>11} {'condense':>11} {'QP':>11} {'other':>5}  "
            f"{'osqp it med/p95':>15}")
    lines += [head, "-" * len(head)]
    for name, p in r["paper"].items():
        ms, sp = p["mpc_ms"], p["split_ms"]
        cell = lambda k, sp=sp: f"{_f(sp[k]['median'], '.2f')}/{_f(sp[k]['p95'], '.1f')}"  # noqa: E731
        lines.append(
            f"{name:<16}{p['steps']:>6}  "
            f"{_f(ms['median'])}/{_f(ms['p95'])}/{_f(ms['max']):>5}".ljust(44)
            + f"{_f(p['iterations']['mean'], '.2f'):>9}  "
            f"{cell('rollout'):>11} {cell('linearize'):>11} {cell('condense'):>11} "
            f"{cell('qp'):>11} {_f(sp['other']['median'], '.2f'):>5}  "
            f"{_f(p['osqp_iter_per_step']['median'], '.0f')}/"
            f"{_f(p['osqp_iter_per_step']['p95'], '.0f'):>6}")
    shares = {k: np.mean([p["split_share"][k] for p in r["paper"].values()])
              for k in next(iter(r["paper"].values()))["split_share"]}
    lines.append("   (max at step " + ", ".join(
        f"{n} {p['max_at_step']} (first step {_f(p['first_step_ms'])} ms, max after it "
        f"{_f(p['mpc_ms_after_first']['max'])})" for n, p in r["paper"].items()) + ")")
    lines.append("   (split cells: median/p95; iters: mean Table-1 iterations per step; "
                 "share of step time: " + ", ".join(f"{k} {v:.0%}" for k, v in shares.items())
                 + ")")
    lines += ["", "2. real-time factor (simulated s / wall s)"]
    head = (f"{'mission':<16}{'sim s':>7}{'process s':>11}{'RTF process':>13}"
            f"{'loop s':>9}{'RTF loop':>10}{'start+exit s':>14}{'cpu/wall':>10}")
    lines += [head, "-" * len(head)]
    for name, q in r["realtime"].items():
        lines.append(f"{name:<16}{q['sim_s']:>7.0f}{q['process_wall_s']:>11.2f}"
                     f"{q['rtf_process']:>13.1f}{q['loop_wall_s']:>9.2f}{q['rtf_loop']:>10.1f}"
                     f"{q['startup_and_exit_s']:>14.2f}"
                     f"{q['process_cpu_s'] / q['process_wall_s']:>10.2f}")
    h = r["horizon"]
    lines += ["", f"3./4. growth with the horizon: {h['what']}"]
    head = (f"{'form':<10}{'hp':>4}{'vars':>6}{'rows':>6}{'nnz P+A':>9}  "
            f"{'step med/p95/max':>18}  {'rollout+lin':>11}{'condense':>9}{'QP med':>8}"
            f"{'osqp it':>8}{'us/it':>7}{'iters':>6}")
    lines += [head, "-" * len(head)]
    for form, rs in h["runs"].items():
        for x in rs:
            sp, qs = x["split_ms"], x["qp_size"]
            lines.append(
                f"{form:<10}{x['hp']:>4}{qs.get('variables', 0):>6}{qs.get('constraints', 0):>6}"
                f"{qs.get('nnz_P', 0) + qs.get('nnz_A', 0):>9}  "
                + f"{_f(x['mpc_ms']['median'])}/{_f(x['mpc_ms']['p95'])}/"
                  f"{_f(x['mpc_ms']['max'])}".rjust(18)
                + f"  {_f(sp['rollout']['median'] + sp['linearize']['median'], '.2f'):>11}"
                f"{_f(sp['condense']['median'], '.2f'):>9}{_f(sp['qp']['median'], '.2f'):>8}"
                f"{_f(x['osqp_iter_per_step']['median'], '.0f'):>8}"
                f"{x['osqp_ms_per_iteration'] * 1e3:>7.1f}{x['iterations']['mean']:>6.2f}")
        e = h["exponent"][form]
        lines.append(f"{'':<10}fitted exponent (t ~ hp^k): step {_f(e['step'], '.2f')}, "
                     f"QP solve {_f(e['qp'], '.2f')}, condense {_f(e['condense'], '.2f')}, "
                     f"rollout+linearize {_f(e['rollout_linearize'], '.2f')}")
    if "profile" in r:
        pr = r["profile"]
        lines += ["", f"profile: {pr['what']} ({pr['steps']} steps)",
                  f"{'function':<58}{'calls/step':>11}{'tot ms':>8}{'cum ms':>8}"]
        for e in pr["key_functions"][:10] + [{"function": "-- top by own time --"}] + \
                pr["top_by_tottime"][:10]:
            if "calls_per_step" not in e:
                lines.append(e["function"])
                continue
            lines.append(f"{e['function'][:58]:<58}{e['calls_per_step']:>11.1f}"
                         f"{e['tottime_ms_per_step']:>8.2f}{e['cumtime_ms_per_step']:>8.2f}")
    lines += ["", f"bench wall time {r['bench_wall_s']:.0f} s; command: "
              + " ".join(r["command"])]
    return "\n".join(lines)


# ---------------------------------------------------------------------------------
# command line
# ---------------------------------------------------------------------------------

def configure_cli(p: argparse.ArgumentParser) -> None:
    """Arguments of ``autopilot bench``."""
    p.add_argument("--out", metavar="DIR", default="runs/bench",
                   help="directory for bench.json (default runs/bench)")
    p.add_argument("--quick", action="store_true",
                   help="smoke run: climb's first 60 s, hp 10/20, no profile")
    p.add_argument("--missions", metavar="LIST",
                   help="comma-separated mission names or files (default climb,heading,turn)")
    p.add_argument("--horizons", metavar="LIST",
                   help="comma-separated hp values, hc = hp - 3 (default 10,20,40,80)")
    p.add_argument("--no-profile", action="store_true", help="skip the cProfile part")


def run_cli(args) -> int:
    """Run ``autopilot bench``; print the table; return the exit code."""
    missions = parse_missions(args.missions) if args.missions is not None else None
    horizons = parse_horizons(args.horizons) if args.horizons is not None else None
    report = run_bench(args.out, missions=missions, horizons=horizons, quick=args.quick,
                       profile=False if args.no_profile else None,
                       log=lambda msg: print(msg, file=sys.stderr, flush=True))
    print(format_table(report))
    print(f"\nwrote {Path(args.out) / 'bench.json'}")
    return 0


def main(argv=None) -> int:
    """``python tools/bench.py [options]``: the same as ``autopilot bench``."""
    from autopilot import cli

    return cli.main(["bench"] + list(sys.argv[1:] if argv is None else argv))
