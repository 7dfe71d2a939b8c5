"""Benchmark of ``autopilot campaign`` (the campaign engine's floors), JSON output.

Measures, on campaigns/heading-dispersed.yaml (the dispersed paper heading change):

1. throughput with 2 workers against 1 (runs per second of the engine loop, the
   cluster's start-up timed apart), floor >= 1.8x on a 2-core machine;
2. the wall time of the whole 200-run campaign command (``autopilot campaign``, plots
   and all), floor < 10 minutes;
3. worker memory over that campaign: each worker process's RSS once every worker has
   flown (2 runs per worker done) against its last sample, floor growth <= 50 MB.

The load average before and after is recorded: colleagues share the machine's cores.

Usage::

    python tools/bench_campaign.py --out runs/bench-campaign       # about 6 minutes
    python tools/bench_campaign.py --throughput-runs 8 --skip-long  # throughput only
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CAMPAIGN = ROOT / "campaigns" / "heading-dispersed.yaml"
FLOORS = {"speedup_2_vs_1": 1.8, "campaign_200_wall_s": 600.0, "rss_growth_mb": 50.0}


def _load() -> list[float]:
    return [round(v, 2) for v in os.getloadavg()]


def throughput(workers: int, n_runs: int) -> dict:
    """Fly the first ``n_runs`` runs on an embedded cluster of ``workers`` processes."""
    from autopilot.apps.campaign.draws import plan_runs
    from autopilot.apps.campaign.engine import Engine
    from autopilot.apps.campaign.spec import load_campaign

    campaign = load_campaign(CAMPAIGN)
    crit = campaign.criteria.as_dict()
    tasks = [{"run": p.run, "criteria": crit, "keep": False, "plots": False,
              "mission_text": p.mission_text, "shown": f"run {p.run}"}
             for p in plan_runs(campaign, range(n_runs))]
    t0 = time.perf_counter()
    with Engine(workers=workers) as engine:
        t_start = time.perf_counter() - t0
        t1 = time.perf_counter()
        results = list(engine.run(tasks))
        t_loop = time.perf_counter() - t1
    statuses = sorted({r["status"] for r in results})
    return {"workers": workers, "runs": n_runs, "cluster_start_s": round(t_start, 2),
            "loop_s": round(t_loop, 2), "runs_per_s": round(n_runs / t_loop, 4),
            "mean_run_wall_s": round(sum(r["wall_s"] for r in results) / n_runs, 3),
            "statuses": statuses}


def _workers_rss(proc) -> dict:
    """pid -> RSS (bytes) of the campaign's Dask worker processes."""
    import psutil

    out = {}
    try:
        for child in psutil.Process(proc.pid).children(recursive=True):
            try:
                if "spawn_main" in " ".join(child.cmdline()):
                    out[child.pid] = child.memory_info().rss
            except (psutil.NoSuchProcess, psutil.AccessDenied):
                continue
    except psutil.NoSuchProcess:
        pass
    return out


def _rows_done(path: Path) -> int:
    try:
        return max(0, len(path.read_text().splitlines()) - 1)
    except OSError:
        return 0


def long_campaign(out: Path, runs: int) -> dict:
    """Time the whole campaign command and sample its workers' RSS every 0.5 s."""
    cmd = [str(Path(sys.executable).parent / "autopilot"), "campaign", str(CAMPAIGN),
           "--out", str(out), "--runs", str(runs), "--quiet"]
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    samples = []  # (t, rows done, {pid: rss})
    while proc.poll() is None:
        samples.append((time.perf_counter() - t0, _rows_done(out / "results.csv"),
                        _workers_rss(proc)))
        time.sleep(0.5)
    wall = time.perf_counter() - t0
    err = proc.stderr.read()
    n_workers = max((len(s[2]) for s in samples), default=0)
    base, last = {}, {}
    for _, done, rss in samples:
        for pid, v in rss.items():
            if done >= 2 * max(1, n_workers) and pid not in base:
                base[pid] = v
            last[pid] = v
    growth = {pid: (last[pid] - base[pid]) / 2**20 for pid in base}
    summary = json.loads((out / "summary.json").read_text())
    return {"command": " ".join(cmd[1:]), "returncode": proc.returncode,
            "stderr_tail": err[-500:], "runs": runs, "wall_s": round(wall, 1),
            "pass_rate": summary.get("pass_rate"), "ci95": summary.get("pass_rate_ci95"),
            "workers": n_workers,
            "rss_mb_at_baseline": {str(p): round(v / 2**20, 1) for p, v in base.items()},
            "rss_mb_last": {str(p): round(last[p] / 2**20, 1) for p in base},
            "rss_growth_mb": {str(p): round(g, 1) for p, g in growth.items()},
            "rss_growth_mb_max": round(max(growth.values()), 1) if growth else None,
            "worker_pids_seen": len(last)}


def main(argv=None) -> int:
    """Run the benchmark; print and write ``bench_campaign.json``."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="runs/bench-campaign", help="output directory")
    ap.add_argument("--throughput-runs", type=int, default=16,
                    help="runs flown with 1 and with 2 workers (default 16)")
    ap.add_argument("--runs", type=int, default=200, help="runs of the long campaign")
    ap.add_argument("--skip-long", action="store_true", help="throughput only")
    args = ap.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    import numpy

    import autopilot

    report = {"machine": {"cpus": os.cpu_count(), "python": platform.python_version(),
                          "numpy": numpy.__version__, "autopilot": autopilot.__version__},
              "load_before": _load(), "campaign": str(CAMPAIGN.relative_to(ROOT))}
    one = throughput(1, args.throughput_runs)
    two = throughput(2, args.throughput_runs)
    report["throughput"] = {"one": one, "two": two,
                            "speedup_2_vs_1": round(two["runs_per_s"] / one["runs_per_s"], 3)}
    if not args.skip_long:
        long_dir = out / f"campaign-{time.strftime('%Y%m%d-%H%M%S')}"
        report["campaign_200"] = long_campaign(long_dir, args.runs)
    report["load_after"] = _load()
    report["floors"] = FLOORS
    checks = {"speedup_2_vs_1": report["throughput"]["speedup_2_vs_1"] >= FLOORS[
        "speedup_2_vs_1"]}
    if "campaign_200" in report:
        c = report["campaign_200"]
        checks["campaign_200_wall_s"] = c["wall_s"] < FLOORS["campaign_200_wall_s"]
        checks["rss_growth_mb"] = (c["rss_growth_mb_max"] is not None
                                   and c["rss_growth_mb_max"] <= FLOORS["rss_growth_mb"])
    report["meets_floors"] = checks
    text = json.dumps(report, indent=2)
    (out / "bench_campaign.json").write_text(text + "\n")
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
