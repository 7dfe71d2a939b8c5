"""A campaign's record: ``results.csv`` as runs finish, ``summary.json``, the run files.

``results.csv`` gets one row per run, appended and flushed as each run finishes (so
an interrupted campaign leaves every finished run), and is rewritten sorted by run
at the end. Cells are written one way only (floats as ``repr``, booleans 1/0,
missing as empty), so two campaigns with the same draws give the same file whatever
the worker count and order, ``wall_s`` aside. Columns: docs/campaigns.md.
"""

from __future__ import annotations

import csv
import io
import math
import os
import time
from pathlib import Path

import numpy as np

from autopilot.analysis.verdict import NOT_FLOWN
from autopilot.apps.campaign.draws import RunPlan
from autopilot.apps.campaign.spec import Campaign
from autopilot.apps.campaign.worker import criteria_columns, criteria_limits, metric_columns
from autopilot.core.errors import AutopilotError
from autopilot.record.log import write_json_atomic

LEAD_COLUMNS = ("run", "seed")
OUTCOME_COLUMNS = ("passed", "status", "cause", "flight_status")
#: how many worst runs summary.json lists per criterion
N_WORST = 5
#: confidence level of the pass-rate interval (two-sided)
CI_LEVEL = 0.95


def result_columns(campaign: Campaign) -> tuple[str, ...]:
    """Every column of the campaign's ``results.csv``, in order."""
    crit = campaign.criteria.as_dict()
    return (LEAD_COLUMNS + campaign.dispersion_columns + OUTCOME_COLUMNS
            + criteria_columns(crit) + metric_columns(campaign.mission) + ("wall_s",))


def cell(v) -> str:
    """One value as results.csv writes it."""
    if v is None:
        return ""
    if isinstance(v, (bool, np.bool_)):
        return "1" if v else "0"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        v = float(v)
        return repr(v) if math.isfinite(v) else ""
    return " ".join(str(v).split())


def make_row(campaign: Campaign, plan: RunPlan, result: dict) -> dict:
    """A ``results.csv`` row (column -> cell text) from a run's plan and outcome."""
    row = {"run": str(plan.run), "seed": str(campaign.seed)}
    row.update({k: cell(v) for k, v in plan.values.items()})
    row["passed"] = "1" if result["status"] == "ok" else "0"
    row["status"] = result["status"]
    row["cause"] = cell(result.get("cause", ""))
    row["flight_status"] = cell(result.get("flight_status", ""))
    row.update({k: cell(v) for k, v in result.get("figures", {}).items()})
    row.update({k: cell(v) for k, v in result.get("metrics", {}).items()})
    row["wall_s"] = cell(round(float(result.get("wall_s", 0.0)), 3))
    return row


class ResultsFile:
    """``results.csv``: rows appended as runs finish, sorted by run on :meth:`finish`.

    Parameters
    ----------
    path : Path
    columns : tuple of str
    rows : list of dict, optional
        Rows already recorded (a resumed campaign's).
    """

    def __init__(self, path: Path, columns, rows=None):
        self.path = Path(path)
        self.columns = tuple(columns)
        self.rows = {int(r["run"]): r for r in (rows or [])}
        self._write_all()
        self._file = open(self.path, "a", newline="", encoding="utf-8")  # noqa: SIM115

    def _line(self, row: dict) -> str:
        buf = io.StringIO()
        csv.writer(buf, lineterminator="\n").writerow([row.get(c, "") for c in self.columns])
        return buf.getvalue()

    def _write_all(self) -> None:
        tmp = self.path.with_suffix(".csv.tmp")
        with open(tmp, "w", newline="", encoding="utf-8") as f:
            csv.writer(f, lineterminator="\n").writerow(self.columns)
            for run in sorted(self.rows):
                f.write(self._line(self.rows[run]))
        os.replace(tmp, self.path)

    def add(self, row: dict) -> None:
        """Append one finished run's row and flush it to disk."""
        self.rows[int(row["run"])] = row
        self._file.write(self._line(row))
        self._file.flush()

    def finish(self) -> None:
        """Close, and rewrite the file sorted by run (atomically)."""
        if not self._file.closed:
            self._file.close()
        self._write_all()


def read_results(path: Path, columns) -> list[dict]:
    """Rows of an existing ``results.csv`` (for ``--resume``).

    Raises
    ------
    AutopilotError
        If the file's columns are not this campaign's (another campaign's directory).
    """
    try:
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.reader(f)
            header = next(reader, None)
            rows = [r for r in reader if header and len(r) == len(header)]
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise AutopilotError(f"{path}: cannot read it ({exc}); allowed: a results.csv "
                             "written by 'autopilot campaign'") from None
    if header is None or tuple(header) != tuple(columns):
        raise AutopilotError(f"{path}: its columns are not this campaign's; allowed: the "
                             "results.csv of the campaign being resumed")
    out = []
    for r in rows:
        row = dict(zip(header, r, strict=True))
        if not row["run"].isdigit():
            continue  # a line cut off by a kill
        out.append(row)
    return out


def clopper_pearson(k: int, n: int, level: float = CI_LEVEL) -> tuple[float, float]:
    """Two-sided Clopper-Pearson interval of a binomial proportion k/n.

    Parameters
    ----------
    k, n : int
        Successes and trials (n >= 1).
    level : float
        Confidence level (0.95: the interval covers the true rate with at least 95 %).

    Returns
    -------
    (float, float)
        ``beta.ppf(a/2, k, n-k+1)`` (0 when k = 0) and ``beta.ppf(1-a/2, k+1, n-k)``
        (1 when k = n), with a = 1 - level.
    """
    from scipy.stats import beta

    a = 1.0 - level
    lo = 0.0 if k == 0 else float(beta.ppf(a / 2.0, k, n - k + 1))
    hi = 1.0 if k == n else float(beta.ppf(1.0 - a / 2.0, k + 1, n - k))
    return lo, hi


def _numbers(rows, col) -> np.ndarray:
    vals = []
    for r in rows:
        try:
            vals.append(float(r.get(col, "")))
        except ValueError:
            continue  # empty (no such leg flown) or a choice of words
    return np.array(vals, dtype=float)


def metric_stats(rows, columns) -> dict:
    """p50/p95/p99/max (and the count) of every numeric column over the runs with a value."""
    out = {}
    for col in columns:
        v = _numbers(rows, col)
        if v.size == 0:
            continue
        p50, p95, p99 = np.percentile(v, [50, 95, 99])
        out[col] = {"n": int(v.size), "p50": float(p50), "p95": float(p95),
                    "p99": float(p99), "max": float(np.max(v))}
    return out


def worst_runs(rows, limits: dict, n: int = N_WORST) -> dict:
    """Per criterion column, the ``n`` runs with the largest figures (failing first).

    Only runs whose figure is non-zero are listed: a criterion that is 0 in every run
    (no fallback, every leg settled) has no worst run, and its list is empty.
    """
    out = {}
    for col, limit in limits.items():
        scored = [(float(r[col]), int(r["run"]), r) for r in rows
                  if r.get(col, "") != "" and float(r[col]) != 0.0]
        scored.sort(key=lambda s: (-s[0], s[1]))
        out[col] = [{"run": run, "value": v, "limit": limit, "status": r["status"],
                     "cause": r["cause"]} for v, run, r in scored[:n]]
    return out


def summarize(campaign: Campaign, rows: list, status: str, extra: dict | None = None) -> dict:
    """The content of ``summary.json`` from the rows recorded so far.

    Parameters
    ----------
    campaign : Campaign
    rows : list of dict
        results.csv rows (cell texts).
    status : str
        ``"complete"`` or ``"interrupted"``.
    extra : dict, optional
        Added at the top level (engine, wall time, ...).

    Returns
    -------
    dict
    """
    n = len(rows)
    k = sum(1 for r in rows if r["passed"] == "1")
    counts = {s: sum(1 for r in rows if r["status"] == s) for s in ("ok", "failed", "error")}
    crit = campaign.criteria.as_dict()
    limits = criteria_limits(crit)
    numeric = criteria_columns(crit) + metric_columns(campaign.mission)
    numeric += tuple(campaign.dispersion_columns) + ("wall_s",)
    summary = {
        "campaign": campaign.name, "campaign_file": campaign.path,
        "mission_file": campaign.mission_path, "description": campaign.description,
        "status": status, "complete": status == "complete" and n == campaign.runs,
        "runs_planned": campaign.runs, "runs_done": n,
        "passed": k, "failed": counts["failed"], "errors": counts["error"],
        "pass_rate": (k / n) if n else None,
        "pass_rate_ci95": list(clopper_pearson(k, n)) if n else None,
        "ci_method": "two-sided 95 % Clopper-Pearson (exact binomial), errors count as not "
                     "passed",
        "seed": campaign.seed, "criteria": crit,
        "dispersions": [{"path": d.path, "kind": d.kind, "relative": d.relative,
                         "params": d.params, "columns": list(d.columns)}
                        for d in campaign.dispersions],
        "metrics": metric_stats(rows, numeric),
        "worst": worst_runs(rows, limits),
        "error_runs": [{"run": int(r["run"]), "cause": r["cause"]} for r in rows
                       if r["status"] == "error"][:50],
        "not_flown_as_asked": sum(1 for r in rows if r.get("flight_status") == NOT_FLOWN),
        "not_flown_runs": [{"run": int(r["run"]), "cause": r["cause"]} for r in rows
                           if r.get("flight_status") == NOT_FLOWN][:50],
        "written": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
    }
    summary.update(extra or {})
    return summary


def write_summary(out_dir: Path, summary: dict) -> None:
    """Write ``summary.json`` atomically."""
    write_json_atomic(Path(out_dir) / "summary.json", summary)


def run_dir_name(run: int, runs: int) -> str:
    """``runs/<run>`` directory name: zero-padded to 4 digits or the widest run number."""
    return f"{run:0{max(4, len(str(max(0, runs - 1))))}d}"


def save_run_files(run_dir: Path, result: dict) -> None:
    """Write a run's returned files and its error series into its directory."""
    run_dir.mkdir(parents=True, exist_ok=True)
    for rel, data in (result.get("files") or {}).items():
        p = run_dir / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_bytes(data)
    series = result.get("series")
    if series is not None:
        np.savez_compressed(run_dir / "errors.npz", **series)


def load_series(runs_dir: Path) -> list[dict]:
    """Every run's error series kept under ``runs/`` (for the envelopes)."""
    out = []
    for p in sorted(Path(runs_dir).glob("*/errors.npz")):
        try:
            with np.load(p) as z:
                out.append({k: z[k] for k in z.files})
        except (OSError, ValueError):
            continue  # a file cut off by a kill: that run is drawn without its series
    return out


def results_table(summary: dict) -> str:
    """The table printed at the end of ``autopilot campaign``."""
    lines = []
    n = summary["runs_done"]
    if n:
        lo, hi = summary["pass_rate_ci95"]
        lines.append(f"{summary['campaign']}: {summary['passed']}/{n} passed "
                     f"({100 * summary['pass_rate']:.1f} %, 95 % CI {100 * lo:.1f}-"
                     f"{100 * hi:.1f} %); {summary['failed']} failed, {summary['errors']} "
                     f"errors; {summary['status']}")
    else:
        lines.append(f"{summary['campaign']}: no run finished; {summary['status']}")
    limits = criteria_limits(summary.get("criteria") or {})
    head = (f"{'criterion':<28} {'limit':>8} {'p50':>9} {'p95':>9} {'max':>9}  worst runs "
            "(non-zero)")
    lines += [head, "-" * len(head)]
    for col, worst in summary["worst"].items():
        st = summary["metrics"].get(col, {})
        runs = ", ".join(f"{w['run']} ({w['value']:.3g})" for w in worst[:3]) or (
            "- (0 in every run)" if st else "- (no run has a figure)")
        limit = limits.get(col, worst[0]["limit"] if worst else math.nan)
        lines.append(f"{col[len('crit.'):]:<28} {limit:>8.4g} {st.get('p50', math.nan):>9.4g} "
                     f"{st.get('p95', math.nan):>9.4g} {st.get('max', math.nan):>9.4g}  {runs}")
    for e in summary.get("error_runs", [])[:5]:
        lines.append(f"error: run {e['run']}: {e['cause'][:150]}")
    if summary.get("not_flown_as_asked"):
        lines.append(f"{summary['not_flown_as_asked']} runs failed as not flown as asked "
                     "(flight_status not_flown_as_asked), e.g.:")
    for e in summary.get("not_flown_runs", [])[:3]:
        lines.append(f"  run {e['run']}: {e['cause'][:150]}")
    return "\n".join(lines)
