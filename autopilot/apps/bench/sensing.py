"""Bench part 6: what flying on sensors costs.

Each mission of parts 1-2 is flown twice in-process with the same controller (the
mission's own): on its own sensors (the paper's missions state ``ideal``) and on the
``realistic`` preset.  Reported per flight: the sensor and estimator stages' wall
time per control period (``summary.json``'s ``sensors.sense_ms``: the truth trace
taken, the suite's samples, every EKF update of the period), the controller's step
(``ctrl_ms``) and the whole loop's period (its wall time over its steps); and the ratios
realistic / ideal of the step and of the period.  The estimator's work is asked
at most 0.3 ms a period (median) and the step within 1.3x of ideal.
"""

from __future__ import annotations

from pathlib import Path

from autopilot.apps.bench.measure import fly_in_process, stats


def _figures(run: dict) -> dict:
    steps = max(1, len(run["rows"]))
    sense = (run["summary"].get("sensors") or {}).get("sense_ms") or {}
    return {"sense_ms": sense, "step_ms": stats(run["mpc_ms"]),
            "period_ms": 1e3 * run["loop_wall_s"] / steps,
            "estimation_rms": (run["summary"].get("estimation") or {}).get("rms"),
            "fallbacks": run["summary"]["fallbacks"]["total"]}


def part_sensing(missions, work: Path, stop_after_s=None) -> dict:
    """Part 6: each mission on ideal and on realistic sensors, interleaved twice (the
    machine's load moves between flights; the better of the two is kept)."""
    out = {}
    for path in missions:
        best = {}
        for rep in range(2):
            for name in ("ideal", "realistic"):
                run = fly_in_process(path, work / f"sensing-{path.stem}-{name}-{rep}",
                                     stop_after_s=stop_after_s, sensors=name)
                fig = _figures(run)
                if name not in best or fig["period_ms"] < best[name]["period_ms"]:
                    best[name] = fig
        ideal, real = best["ideal"], best["realistic"]
        out[path.stem] = {
            "ideal": ideal, "realistic": real,
            "step_ratio": (real["step_ms"]["median"] / ideal["step_ms"]["median"]
                           if ideal["step_ms"]["median"] else float("nan")),
            "period_ratio": (real["period_ms"] / ideal["period_ms"]
                             if ideal["period_ms"] else float("nan"))}
    return out


def sensing_lines(part: dict, fmt) -> list[str]:
    """The table's lines of part 6."""
    lines = ["", "flying on sensors: realistic against ideal, same controller",
             f"  {'mission':<10} {'estimator ms/period':>20} {'step ms ideal/real':>19} "
             f"{'step x':>7} {'period ms ideal/real':>21} {'period x':>9}"]
    for name, r in part.items():
        sense = r["realistic"]["sense_ms"] or {}
        lines.append(
            f"  {name:<10} {fmt(sense.get('median'), '.3f'):>9} (p95 "
            f"{fmt(sense.get('p95'), '.3f')}) {fmt(r['ideal']['step_ms']['median'], '.2f'):>9}"
            f"/{fmt(r['realistic']['step_ms']['median'], '.2f'):<9} "
            f"{fmt(r['step_ratio'], '.2f'):>7} {fmt(r['ideal']['period_ms'], '.2f'):>10}/"
            f"{fmt(r['realistic']['period_ms'], '.2f'):<10} {fmt(r['period_ratio'], '.2f'):>9}")
    return lines


__all__ = ["part_sensing", "sensing_lines"]
