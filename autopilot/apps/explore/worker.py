"""One generated mission, flown and judged in a worker process (``autopilot explore``).

:func:`explore_run` is the task the campaign engine sends: the mission as YAML text,
flown with :func:`autopilot.flight.fly` into a temporary directory, judged by
:func:`autopilot.apps.explore.judge.judge_run`; it returns plain data (the verdicts, and
the mission text when an invariant broke, so the caller can keep it).
"""

from __future__ import annotations

import math
import time

from autopilot.apps.campaign.worker import one_run
from autopilot.apps.explore.judge import failures, judge_run
from autopilot.core.yamldoc import parse_yaml
from autopilot.mission import parse_mission


def _wind_mps(mission) -> float:
    w = mission.initial.wind_ned_mps
    return float(math.hypot(w[0], w[1]))


def explore_run(task: dict) -> dict:
    """Fly one generated mission and judge it.

    Parameters
    ----------
    task : dict
        ``run`` (int), ``mission_text`` (YAML), ``shown`` (its name in messages),
        ``kind`` (the generator's kind).

    Returns
    -------
    dict
        ``run``, ``status`` (``ok``: every invariant kept; ``failed``: one broke;
        ``error``: the mission could not be flown, with ``cause``), ``cause`` (the
        broken invariants, one line), ``failed`` (their names), ``verdicts`` (plain
        dicts), ``flight_status``, ``t_end_s``, ``wall_s``, ``mission``, ``kind``,
        ``aircraft``, ``sensors``, ``wind_mps`` and ``mission_text`` (kept when not ok).
    """
    t0 = time.perf_counter()
    out = {"run": int(task["run"]), "status": "error", "cause": "", "failed": [],
           "verdicts": [], "flight_status": "", "t_end_s": math.nan,
           "kind": task.get("kind", ""), "mission": "", "aircraft": "", "sensors": "",
           "wind_mps": math.nan, "mission_text": task["mission_text"]}
    with one_run(out, f"autopilot-explore{task['run']}-") as tmp:
        from autopilot.flight import fly

        mission = parse_mission(parse_yaml(task["mission_text"], task["shown"]),
                                task["shown"])
        out.update(mission=mission.name, aircraft=mission.aircraft or "c172p",
                   sensors=mission.sensors.name,
                   wind_mps=_wind_mps(mission))
        result = fly(mission, tmp / "run", plots=False)
        verdicts = judge_run(mission, tmp / "run")
        bad = failures(verdicts)
        out.update(flight_status=result.status, t_end_s=float(result.summary["t_end_s"]),
                   verdicts=[v.as_dict() for v in verdicts],
                   failed=sorted({v.invariant for v in bad}),
                   status="failed" if bad else "ok",
                   cause="; ".join(f"{v.invariant}"
                                   + (f" (leg {v.leg})" if v.leg is not None else "")
                                   + f": {v.detail}" for v in bad))
        if result.status == "plant_health":
            out["status"] = "failed"
            out["failed"] = sorted(set(out["failed"]) | {"plant_health"})
            out["cause"] = "; ".join(c for c in (f"plant_health: {result.reason}",
                                                 out["cause"]) if c)
    if out["status"] == "ok":
        out["mission_text"] = ""
    out["wall_s"] = time.perf_counter() - t0
    return out


__all__ = ["explore_run"]
