"""``autopilot explore``: generated missions flown on the campaign engine and judged.

Run ``k`` of an exploration flies mission ``k`` of the generator (its kind and
aircraft taken in turn from ``--kind`` and ``--aircraft``, its geometry from
``(--seed, k)``), on the campaign engine's workers (one flight per task, as a
campaign's), and judges it by every invariant of :mod:`autopilot.apps.explore.judge`.
It writes ``OUT/results.csv`` (a row per run, in the order the runs finish, sorted at
the end), ``OUT/summary.json`` (the counts, the share that kept every invariant with
its 95 % interval, each invariant's failures) and every mission that broke an
invariant as ``OUT/failures/<mission>.yaml`` (with ``--keep DIR``, also into DIR: the
regression folder).  Exit 0 when every run kept every invariant, 4 when one did not
(a flight not flown as asked), 2 on bad options, 130 interrupted.
"""

from __future__ import annotations

import csv
import json
import sys
import time
from datetime import datetime
from pathlib import Path

from autopilot.core.errors import AutopilotError

EXIT_OK, EXIT_USER_ERROR, EXIT_NOT_AS_ASKED, EXIT_INTERRUPTED = 0, 2, 4, 130
HELP = "fly generated missions (routes, loiters, set points) and judge every invariant"
#: the columns of results.csv
COLUMNS = ("run", "kind", "aircraft", "sensors", "wind_mps", "mission", "status",
           "flight_status", "failed", "t_end_s", "wall_s", "cause")
#: the most runs one exploration flies
MAX_RUNS = 1_000_000


def configure_cli(p) -> None:
    """Add ``autopilot explore``'s arguments to its parser."""
    from autopilot.apps.explore.generate import KINDS

    p.add_argument("--kind", default=",".join(KINDS),
                   help=f"mission kinds, comma-separated, taken in turn (default: all: "
                        f"{', '.join(KINDS)})")
    p.add_argument("--runs", type=int, default=20, metavar="N",
                   help="missions to fly (default 20)")
    p.add_argument("--aircraft", default="c172p", metavar="NAMES",
                   help="aircraft, comma-separated, taken in turn (default c172p)")
    p.add_argument("--seed", type=int, default=1, help="the generator's seed (default 1)")
    p.add_argument("--first", type=int, default=0, metavar="K",
                   help="the first mission index (default 0): --first 500 --runs 100 "
                        "flies missions 500..599 of the seed")
    p.add_argument("--wind-max", type=float, default=15.0, metavar="MPS",
                   help="the strongest steady wind drawn, m/s (default 15)")
    p.add_argument("--sensors", default="ideal,realistic",
                   help="sensor presets drawn from (default ideal,realistic)")
    p.add_argument("--workers", type=int, metavar="N",
                   help="worker processes (default: one per core)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on an existing Dask cluster, e.g. tcp://10.0.0.5:8786")
    p.add_argument("--out", metavar="DIR",
                   help="output directory (default runs/explore-<timestamp>/)")
    p.add_argument("--keep", metavar="DIR",
                   help="also copy every mission that broke an invariant into DIR "
                        "(the regression folder, e.g. tests/regressions)")
    p.add_argument("--quiet", action="store_true", help="no progress lines and no table")


def _list(value: str, what: str, allowed=None) -> tuple:
    items = tuple(v.strip() for v in str(value).split(",") if v.strip())
    if not items:
        raise AutopilotError(f"--{what} {value!r}: allowed a comma-separated list")
    if allowed is not None:
        bad = [v for v in items if v not in allowed]
        if bad:
            raise AutopilotError(f"--{what} {bad[0][:40]!r}: allowed "
                                 f"{', '.join(allowed)}")
    return items


def _options(args) -> dict:
    """The checked options (one line, exit 2, on a bad one)."""
    from autopilot.apps.console import aircraft_arg
    from autopilot.apps.explore.generate import KINDS
    from autopilot.sensors.config import PRESETS

    if not 1 <= args.runs <= MAX_RUNS:
        raise AutopilotError(f"--runs {args.runs}: allowed 1..{MAX_RUNS}")
    if not 0 <= args.seed <= 2**31 - 1 or not 0 <= args.first <= 2**31 - 1:
        raise AutopilotError(f"--seed {args.seed} / --first {args.first}: allowed "
                             f"integers 0..{2**31 - 1}")
    if not 0.0 <= args.wind_max <= 30.0:
        raise AutopilotError(f"--wind-max {args.wind_max:g}: allowed 0..30 m/s")
    return {"kinds": _list(args.kind, "kind", KINDS),
            "aircraft": tuple(aircraft_arg(a) for a in _list(args.aircraft, "aircraft")),
            "sensors": _list(args.sensors, "sensors", PRESETS)}


def _envelopes(aircraft: tuple, quiet: bool) -> dict:
    """Each aircraft's generator envelope (its limits derived: slow the first time)."""
    from autopilot.apps.explore.generate import Envelope
    from autopilot.model.envelope import limits_for

    out = {}
    for name in aircraft:
        if not quiet:
            print(f"explore: deriving the {name}'s envelope (a first run of an aircraft "
                  "compiles its model: up to a minute)", file=sys.stderr, flush=True)
        out[name] = Envelope.of(limits_for(name))
    return out


def plan_tasks(opts: dict, envs: dict, seed: int, first: int, runs: int, wind_max: float,
               out: Path) -> list[dict]:
    """The tasks of runs ``first .. first + runs - 1``: kind and aircraft in turn.

    Parameters
    ----------
    opts : dict
        :func:`_options`' ``kinds``, ``aircraft`` and ``sensors``.
    envs : dict
        Aircraft -> :class:`autopilot.apps.explore.generate.Envelope`.
    seed, first, runs : int
    wind_max : float
    out : Path
        Where the missions are shown from (their names in messages).

    Returns
    -------
    list of dict
        :func:`autopilot.apps.explore.worker.explore_run` tasks.
    """
    from autopilot.apps.campaign.draws import mission_yaml
    from autopilot.apps.explore.generate import generate

    kinds, aircraft = opts["kinds"], opts["aircraft"]
    tasks = []
    for k in range(first, first + runs):
        kind = kinds[k % len(kinds)]
        name = aircraft[(k // len(kinds)) % len(aircraft)]
        doc = generate(kind, envs[name], seed, k, wind_max_mps=wind_max,
                       sensors=opts["sensors"])
        tasks.append({"run": k, "kind": kind, "mission_text": mission_yaml(doc),
                      "shown": str(out / "missions" / f"{doc['mission']}.yaml")})
    return tasks


def _row(res: dict) -> dict:
    return {c: (";".join(res[c]) if c == "failed" else res.get(c, "")) for c in COLUMNS}


def _keep(res: dict, dirs) -> None:
    """Write a mission that broke an invariant, with what broke as its header."""
    text = res["mission_text"]
    header = "".join(f"# {line}\n" for line in (
        f"explore: {res['status']}: {', '.join(res['failed']) or res['cause'][:200]}",
        *(c.strip()[:300] for c in res["cause"].split(";") if c.strip())))
    for d in dirs:
        d.mkdir(parents=True, exist_ok=True)
        (d / f"{res['mission'] or ('run-' + str(res['run']))}.yaml").write_text(
            header + text, encoding="utf-8")


def summarize(rows: list, status: str, extra: dict) -> dict:
    """The exploration's summary: counts, the share that kept every invariant with its
    95 % Clopper-Pearson interval, each invariant's failures, the errors.

    Parameters
    ----------
    rows : list of dict
        ``results.csv``'s rows.
    status : str
        ``complete`` or ``interrupted``.
    extra : dict
        Added as it is (the options, the engine, the wall time).

    Returns
    -------
    dict
    """
    from autopilot.apps.campaign.report import clopper_pearson

    n = len(rows)
    ok = sum(1 for r in rows if r["status"] == "ok")
    by_inv = {}
    for r in rows:
        for inv in filter(None, str(r["failed"]).split(";")):
            by_inv.setdefault(inv, []).append(int(r["run"]))
    lo, hi = clopper_pearson(ok, n) if n else (float("nan"), float("nan"))
    return {"status": status, "runs": n, "kept_every_invariant": ok,
            "share": ok / n if n else float("nan"), "ci95": [lo, hi],
            "errors": sum(1 for r in rows if r["status"] == "error"),
            "failures_by_invariant": {k: {"count": len(v), "runs": v[:50]}
                                      for k, v in sorted(by_inv.items())},
            "fly_aways": len(by_inv.get("fly_away", [])), **extra}


def results_table(summary: dict) -> str:
    """The lines ``autopilot explore`` prints at the end."""
    lo, hi = summary["ci95"]
    lines = [f"{summary['runs']} runs: {summary['kept_every_invariant']} kept every "
             f"invariant ({100 * summary['share']:.1f} %, 95 % CI {100 * lo:.1f}-"
             f"{100 * hi:.1f} %); {summary['fly_aways']} fly-aways, "
             f"{summary['errors']} errors; {summary['status']}"]
    for inv, f in summary["failures_by_invariant"].items():
        lines.append(f"  {inv:18s} broken in {f['count']} runs: "
                     + ", ".join(str(r) for r in f["runs"][:12]))
    return "\n".join(lines)


def _default_out() -> Path:
    return Path("runs") / f"explore-{datetime.now():%Y%m%d-%H%M%S}"


def _fly_all(engine, tasks, out: Path, keep_dirs, show: bool) -> tuple[list, str]:
    """Fly the tasks, write each row as it comes, keep the failures; (rows, status)."""
    rows, status, t0 = [], "complete", time.perf_counter()
    with open(out / "results.csv", "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        try:
            for res in engine.run(tasks, fn=_task_fn()):
                rows.append(_row(res))
                w.writerow(rows[-1])
                f.flush()
                if res["status"] != "ok":
                    _keep(res, keep_dirs)
                if show:
                    _progress(res, rows, len(tasks), time.perf_counter() - t0)
        except KeyboardInterrupt:
            status = "interrupted"
    rows.sort(key=lambda r: int(r["run"]))
    with open(out / "results.csv", "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        w.writerows(rows)
    return rows, status


def _task_fn():
    from autopilot.apps.explore.worker import explore_run

    return explore_run


def _progress(res: dict, rows: list, total: int, wall_s: float) -> None:
    n = len(rows)
    bad = sum(1 for r in rows if r["status"] != "ok")
    eta = wall_s / n * (total - n)
    line = (f"explore: {n}/{total} runs, {bad} not ok, ETA {eta / 60:.1f} min; run "
            f"{res['run']} {res['status']}")
    if res["status"] != "ok":
        line += f": {res['cause'][:160]}"
    print(line, file=sys.stderr, flush=True)


def run_cli(args) -> int:
    """Run ``autopilot explore``; returns the exit code."""
    from autopilot.apps.campaign.engine import Engine
    from autopilot.record.log import check_out_dir

    opts = _options(args)
    out = Path(args.out) if args.out else _default_out()
    engine = Engine(workers=args.workers, scheduler=args.scheduler)   # checks the options
    check_out_dir(out, holds=("results.csv", "summary.json"), what="an exploration")
    show = not args.quiet
    envs = _envelopes(opts["aircraft"], args.quiet)
    tasks = plan_tasks(opts, envs, args.seed, args.first, args.runs, args.wind_max, out)
    keep_dirs = [out / "failures"] + ([Path(args.keep)] if args.keep else [])
    t0 = time.perf_counter()
    with engine:
        info = engine.describe()
        if show:
            print(f"explore: {len(tasks)} missions ({', '.join(opts['kinds'])}; "
                  f"{', '.join(opts['aircraft'])}) on {info['workers']} workers; "
                  f"results in {out}/", file=sys.stderr, flush=True)
        rows, status = _fly_all(engine, tasks, out, keep_dirs, show)
    summary = summarize(rows, status, {
        "options": {"kinds": opts["kinds"], "aircraft": opts["aircraft"],
                    "sensors": opts["sensors"], "seed": args.seed, "first": args.first,
                    "runs": args.runs, "wind_max_mps": args.wind_max},
        "engine": info, "wall_s": time.perf_counter() - t0})
    (out / "summary.json").write_text(json.dumps(summary, indent=2), encoding="utf-8")
    if show:
        print(results_table(summary))
    if status == "interrupted":
        return EXIT_INTERRUPTED
    return EXIT_OK if summary["kept_every_invariant"] == summary["runs"] else \
        EXIT_NOT_AS_ASKED


__all__ = ["COLUMNS", "EXIT_NOT_AS_ASKED", "configure_cli", "plan_tasks", "results_table",
           "run_cli", "summarize"]
