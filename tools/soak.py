"""Soak benchmark: one hour of flight in one process, memory and step time.

Usage, from the repository root with the package installed (``pip install -e .``)::

    python tools/soak.py                          # missions/soak.yaml; soak.json in runs/soak-*
    python tools/soak.py --out /tmp/soak --mission missions/tour-gusty.yaml

Flies the mission in-process through the project's flight runner
(:func:`autopilot.flight.fly`, JSBSim c172p and INL-MPC, no plots) and measures:

- **memory**: the process's resident set size (``/proc/self/statm``) at every minute of
  flight; the growth from the end of the first minute (imports, JSBSim, OSQP set-up
  and the first QP shapes all done) to the end of the flight, the growth from the
  first step, and the least-squares slope in MB per hour. Criterion: growth <= 20 MB.
- **step time**: the controller's step (``ctrl_ms`` of ``flight.csv``, all iterations)
  and the whole loop step (wall time between two control steps: plant, sequencer,
  controller, log), median over the first and the last ``--window-min`` minutes of
  flight. Criterion: last / first <= 1.2 for the controller step. The loop step's CPU
  time (``time.process_time``) is reported too: on shared cores a change of load
  moves wall times, not CPU times, so it tells a slower program from a busier machine.

Like ``autopilot bench``: the machine, the load average before and after, CPU time over
wall time (a ratio well below 1 means the flight waited for a CPU that other work held),
the commit and the command line go into ``soak.json``; the figures are reported, and
``"passed"`` says whether both criteria hold. Exit code 0 either way (2 on bad input).
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import resource
import sys
import time
from pathlib import Path

import numpy as np

from autopilot.apps.bench.measure import code_version, loadavg, machine_info, stats
from autopilot.core.errors import AutopilotError

REPO_ROOT = Path(__file__).resolve().parents[1]
DEFAULT_MISSION = REPO_ROOT / "missions" / "soak.yaml"
#: the soak's criteria
MAX_RSS_GROWTH_MB = 20.0
MAX_STEP_RATIO = 1.2
#: RSS is sampled every this many seconds of flight
RSS_EVERY_S = 60.0
PAGE_BYTES = os.sysconf("SC_PAGE_SIZE")


def rss_mb() -> float:
    """The resident set size of this process, MB (from /proc/self/statm)."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * PAGE_BYTES / 2**20


class Sampler:
    """The flight runner's progress callback: loop step times and RSS samples."""

    def __init__(self):
        self.t_s: list[float] = []
        self.wall: list[float] = []
        self.cpu: list[float] = []
        self.rss: list[tuple[float, float]] = []
        self._next_rss_s = 0.0

    def __call__(self, t_s, total_s, leg_index, leg_name):
        """Record the wall clock at mission time ``t_s``; RSS every ``RSS_EVERY_S``."""
        self.t_s.append(float(t_s))
        self.wall.append(time.perf_counter())
        self.cpu.append(time.process_time())
        if t_s >= self._next_rss_s - 1e-9:
            self.rss.append((float(t_s), rss_mb()))
            self._next_rss_s += RSS_EVERY_S


def window_medians(t_s, values, window_s: float) -> dict:
    """Median of ``values`` over the first and the last ``window_s`` of ``t_s``."""
    t, v = np.asarray(t_s, dtype=float), np.asarray(values, dtype=float)
    first = v[t < t[0] + window_s]
    last = v[t >= t[-1] - window_s]
    out = {"first": stats(first), "last": stats(last)}
    out["ratio_median_last_over_first"] = float(np.median(last) / np.median(first))
    return out


def memory_figures(samples, final_mb: float) -> dict:
    """RSS growth figures from ``[(t_s, MB), ...]`` and the RSS at the end."""
    t = np.array([s[0] for s in samples] + [samples[-1][0] + RSS_EVERY_S])
    mb = np.array([s[1] for s in samples] + [final_mb])
    warm = mb[1] if len(mb) > 2 else mb[0]  # after the first minute of flight
    slope = float(np.polyfit(t / 3600.0, mb, 1)[0]) if len(mb) > 2 else float("nan")
    return {"rss_first_step_mb": float(mb[0]), "rss_after_first_minute_mb": float(warm),
            "rss_end_mb": float(final_mb), "rss_max_mb": float(mb.max()),
            "growth_mb": float(final_mb - warm),
            "growth_from_first_step_mb": float(final_mb - mb[0]),
            "slope_mb_per_hour": slope,
            "peak_rss_process_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
            "samples": [[round(a, 1), round(b, 2)] for a, b in zip(t, mb, strict=True)]}


def log_rows_mb(rows) -> float:
    """What the flight runner's in-memory log (``FlightLog.rows``) holds, MB.

    It keeps every row as a list of Python numbers and strings for the summary's
    metrics, so it grows with the flight: this much of the RSS growth is that log.
    Estimated from the CSV's rows rebuilt the same way (``sys.getsizeof`` of the list
    and of each value; small ints and empty strings are shared, counted anyway).
    """
    def value(text):
        for cast in (int, float):
            try:
                return cast(text)
            except ValueError:
                pass
        return text

    if not rows:
        return 0.0
    sample = [[value(v) for v in r.values()] for r in rows[:: max(1, len(rows) // 50)]]
    per_row = np.mean([sys.getsizeof(r) + sum(sys.getsizeof(v) for v in r) for r in sample])
    return float(per_row * len(rows) / 2**20)


def soak(mission_path: Path, out: Path, window_min: float) -> dict:
    """Fly the mission once and return the soak figures (see the module docstring)."""
    from autopilot.flight import fly
    from autopilot.mission import load_mission
    from autopilot.record.log import check_out_dir

    mission = load_mission(mission_path)
    check_out_dir(out / "flight")
    window_s = 60.0 * window_min
    if mission.longest_s < 2 * window_s:
        raise AutopilotError(f"{mission_path}: lasts at most {mission.longest_s:g} s; "
                             f"allowed: a mission of at least 2 x --window-min")
    load_before = loadavg()
    sampler = Sampler()
    cpu0, wall0 = time.process_time(), time.perf_counter()
    result = fly(mission, out / "flight", plots=False, progress=sampler)
    cpu_s, wall_s = time.process_time() - cpu0, time.perf_counter() - wall0
    final_mb = rss_mb()

    with open(out / "flight" / "flight.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    t_csv = [float(r["t_s"]) for r in rows]
    mpc_ms = [float(r["ctrl_ms"]) for r in rows]
    loop_ms = np.diff(sampler.wall) * 1e3  # step k: from its callback to the next one
    mpc = window_medians(t_csv, mpc_ms, window_s)
    loop = window_medians(sampler.t_s[:-1], loop_ms, window_s)
    # CPU time per loop step: what the step costs whatever else the cores are doing
    # (wall time also counts the waits for a CPU that colleagues' work holds)
    loop_cpu = window_medians(sampler.t_s[:-1], np.diff(sampler.cpu) * 1e3, window_s)
    memory = memory_figures(sampler.rss, final_mb)
    memory["flight_log_rows_mb"] = log_rows_mb(rows)
    passed = {"rss_growth": memory["growth_mb"] <= MAX_RSS_GROWTH_MB,
              "step_time": mpc["ratio_median_last_over_first"] <= MAX_STEP_RATIO}
    return {
        "tool": "tools/soak.py", "command": " ".join([Path(sys.argv[0]).name] + sys.argv[1:]),
        "mission": str(mission_path), "status": result.status, "reason": result.reason,
        "flight_s": t_csv[-1] + mission.settings.dt_s if t_csv else 0.0,
        "steps": len(rows), "wall_s": wall_s, "cpu_s": cpu_s,
        "cpu_over_wall": cpu_s / wall_s if wall_s > 0 else None,
        "fallbacks": sum(int(r["fallback"]) for r in rows),
        "window_s": window_s, "memory": memory,
        "controller_step_ms": mpc, "loop_step_ms": loop, "loop_step_cpu_ms": loop_cpu,
        "criteria": {"rss_growth_mb_max": MAX_RSS_GROWTH_MB,
                     "step_time_ratio_max": MAX_STEP_RATIO},
        "passed": passed, "all_passed": all(passed.values()),
        "loadavg_before": load_before, "loadavg_after": loadavg(),
        "machine": machine_info(), "code": code_version(),
    }


def main(argv=None) -> int:
    """Run the soak benchmark; print a short report and write ``soak.json``."""
    p = argparse.ArgumentParser(prog="tools/soak.py", description=__doc__.splitlines()[0])
    p.add_argument("--mission", default=str(DEFAULT_MISSION), help="mission file "
                   "(default missions/soak.yaml, one hour)")
    p.add_argument("--out", help="output directory (default runs/soak-<timestamp>)")
    p.add_argument("--window-min", type=float, default=10.0,
                   help="minutes of flight at each end compared (default 10)")
    args = p.parse_args(argv)
    out = Path(args.out) if args.out else Path("runs") / time.strftime("soak-%Y%m%d-%H%M%S")
    try:
        if not args.window_min > 0:
            raise AutopilotError(f"--window-min {args.window_min}: allowed a number > 0")
        report = soak(Path(args.mission), out, args.window_min)
    except AutopilotError as exc:
        print(f"soak: error: {exc}", file=sys.stderr)
        return 2
    (out / "soak.json").write_text(json.dumps(report, indent=2) + "\n")
    m, c, lp = report["memory"], report["controller_step_ms"], report["loop_step_ms"]
    print(f"{report['mission']}: {report['status']}, {report['flight_s']:.0f} s of flight "
          f"in {report['wall_s']:.0f} s wall (cpu/wall {report['cpu_over_wall']:.2f}), "
          f"{report['fallbacks']} fallbacks")
    print(f"RSS {m['rss_after_first_minute_mb']:.1f} MB after the first minute -> "
          f"{m['rss_end_mb']:.1f} MB at the end: growth {m['growth_mb']:+.1f} MB "
          f"(from the first step {m['growth_from_first_step_mb']:+.1f} MB, slope "
          f"{m['slope_mb_per_hour']:+.2f} MB/h; criterion <= {MAX_RSS_GROWTH_MB:g}); the "
          f"in-memory flight log holds ~{m['flight_log_rows_mb']:.1f} MB of it")
    print(f"controller step median {c['first']['median']:.2f} ms (first "
          f"{args.window_min:g} min) -> {c['last']['median']:.2f} ms (last): ratio "
          f"{c['ratio_median_last_over_first']:.3f} (criterion <= {MAX_STEP_RATIO:g}); "
          f"loop step {lp['first']['median']:.2f} -> {lp['last']['median']:.2f} ms, "
          f"ratio {lp['ratio_median_last_over_first']:.3f}; loop step CPU time ratio "
          f"{report['loop_step_cpu_ms']['ratio_median_last_over_first']:.3f}")
    print(f"load average before {report['loadavg_before']}, after {report['loadavg_after']}; "
          f"passed: {report['passed']}; {out / 'soak.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
