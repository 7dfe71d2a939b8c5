"""The figures of the shipped fault missions (docs/faults.md), flown and measured.

Usage, from the repository root with the package installed (``pip install -e .``)::

    python tools/fault_figures.py                    # flies missions/faults/*.yaml
    python tools/fault_figures.py --out /tmp/faults  # fault_figures.json and the runs
    python tools/fault_figures.py --no-jam-reactions # the jams, only told to the MPC

Flies every mission of ``missions/faults/`` once with ``autopilot.flight.fly`` (JSBSim
c172p, INL-MPC, no plots) and the sensor and solver missions' flight without its
fault (``vt-nan.yaml`` with its ``faults:`` emptied; the three differ only in their
fault), then measures from each ``flight.csv`` the figures
``tests/flight/test_fault_missions.py`` asserts; the faults of real sensors
(``gps-lost``, ``pitot-freeze``, ``mag-bias``) give the figures of
``tests/sensors/test_sensor_faults_flown.py``.  Each run directory is
``--out/<mission>``; ``autopilot fly missions/faults/<mission>.yaml`` flies the same
flight.  Writes ``fault_figures.json`` and prints one line per figure.

``--no-jam-reactions`` flies only the two jam missions with the flight loop's jam
reactions off (``autopilot.mission.targets.jam_target`` replaced by the identity): the
controller still plans with the stuck input fixed, but the sideslip is weighted as
the leg asks, the bank limit and the rate bounds are the leg's.  A flight that hits
the ground is reported with its reason.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from pathlib import Path

import numpy as np

from autopilot.analysis.settling import settled_from
from autopilot.core.states import wrap_180
from autopilot.flight import fly
from autopilot.mission import load_mission
from autopilot.mission.targets import BEST_GLIDE_RATIO, BEST_GLIDE_VT_MPS
from autopilot.record.log import read_log

FAULTS = Path(__file__).resolve().parents[1] / "missions" / "faults"


def _run(out: Path, name: str, strip: bool = False):
    mission = load_mission(FAULTS / f"{name}.yaml")
    if strip:
        mission = dataclasses.replace(mission, faults=())
    run = out / (name + ("-fault-free" if strip else ""))
    res = fly(mission, run, plots=False)
    return mission, read_log(run / "flight.csv"), res.summary


def engine_figures(log, summary, mission) -> dict:
    """Glide figures after the engine failure."""
    t = log["t_s"]
    t_fail = mission.faults[0].at_s
    after, late, glide = t >= t_fail, t >= t_fail + 20.0, t >= t_fail + 30.0
    xn, ye, h = (log[c][glide] for c in ("xN_m", "yE_m", "h_m"))
    ratio = float(np.sum(np.hypot(np.diff(xn), np.diff(ye))) / (h[0] - h[-1]))
    return {"status": summary["status"], "max_abs_phi_deg": float(np.max(np.abs(
        log["phi_deg"][after]))), "max_abs_dpsi_deg": float(np.max(np.abs(wrap_180(
            log["psi_deg"][after] - summary["glide"]["psi_deg"])))),
        "max_abs_dvt_after_20_s_mps": float(np.max(np.abs(log["vt_mps"][late]
                                                          - BEST_GLIDE_VT_MPS))),
        "max_alpha_deg": float(np.max(log["alpha_deg"][after])),
        "glide_ratio": ratio, "glide_ratio_vs_best_pct": 100.0 * (ratio / BEST_GLIDE_RATIO
                                                                  - 1.0),
        "height_lost_m": float(h[0] - h[-1]), "fallbacks": summary["fallbacks"]["total"]}


def jam_figures(log, summary) -> dict:
    """Heading change with a jammed surface (the last leg: the heading change)."""
    leg = summary["legs"][-1]
    t = log["t_s"]
    sel = t >= leg["t_start_s"]
    err = wrap_180(log["psi_deg"][sel] - 90.0)
    return {"within_2_deg_after_s": settled_from(t[sel], err, 2.0) - leg["t_start_s"],
            "within_1_deg_after_s": settled_from(t[sel], err, 1.0) - leg["t_start_s"],
            "max_abs_phi_deg": float(np.max(np.abs(log["phi_deg"]))),
            "max_abs_dh_m": float(np.max(np.abs(log["h_m"] - 1000.0))),
            "max_abs_beta_deg": float(np.max(np.abs(log["beta_deg"]))),
            "fallbacks": summary["fallbacks"]["total"]}


def compare_figures(log, ref, summary) -> dict:
    """A sensor or solver fault's flight against the fault-free one."""
    return {"max_abs_dh_m": float(np.max(np.abs(log["h_m"] - ref["h_m"]))),
            "max_abs_dpsi_deg": float(np.max(np.abs(wrap_180(log["psi_deg"]
                                                          - ref["psi_deg"])))),
            "max_abs_dvt_mps": float(np.max(np.abs(log["vt_mps"] - ref["vt_mps"]))),
            "flagged_steps": int(np.sum(log["sensor"] != "")),
            "fallbacks": summary["fallbacks"]}


def _flagged_s(log, what):
    """Times of the rows whose ``sensor`` column names ``what`` (e.g. ``gps:lost``)."""
    return log["t_s"][[what in str(v).split(";") for v in log["sensor"]]]


def real_sensor_figures(name, log, summary, fault) -> dict:
    """The figures of a fault on the realistic sensors: when the estimator
    flagged it, the estimate's errors, and the held outputs' largest errors."""
    t = log["t_s"]
    late = t >= 10.0
    flag = {"gps-lost": "gps:lost", "pitot-freeze": "pitot:frozen",
            "mag-bias": "mag:inconsistent"}[name]
    flagged = _flagged_s(log, flag)
    pos = np.hypot(log["est_xN_m"] - log["xN_m"], log["est_yE_m"] - log["yE_m"])
    end = fault.at_s + (fault.for_s or 0.0)
    out = {"status": summary["status"], "fallbacks": summary["fallbacks"]["total"],
           "flagged_after_s": float(flagged[0] - fault.at_s) if flagged.size else None,
           "max_abs_dh_m": float(np.max(np.abs(log["h_m"] - log["h_sp_m"])[late])),
           "max_abs_dvt_mps": float(np.max(np.abs(log["vt_mps"] - log["vt_sp_mps"])[late])),
           "max_abs_vt_est_err_mps": float(np.max(np.abs(log["est_vt_mps"]
                                                         - log["vt_mps"])[late])),
           "max_abs_psi_est_err_deg": float(np.max(np.abs(wrap_180(
               log["est_psi_deg"] - log["psi_deg"]))))}
    if name == "gps-lost":
        k = int(np.searchsorted(t, end))
        out.update(pos_err_at_fault_end_m=float(pos[k]), pos_err_end_m=float(pos[-1]),
                   pos_err_before_m=float(pos[int(np.searchsorted(t, fault.at_s)) - 1]))
    if name == "pitot-freeze":
        out["max_abs_dvt_mps_from_40_s"] = float(np.max(np.abs(
            log["vt_mps"] - log["vt_sp_mps"])[t >= 40.0]))
    if name == "mag-bias":
        out["max_abs_psi_minus_90_deg_from_60_s"] = float(np.max(np.abs(wrap_180(
            log["psi_deg"] - 90.0))[t >= 60.0]))
    return out


def main(argv=None) -> int:
    """Fly, measure, print and write ``fault_figures.json``; exit 0."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--no-jam-reactions", action="store_true",
                    help="fly the jam missions without the flight loop's jam reactions")
    ap.add_argument("--out", type=Path, default=None,
                    help="directory for the runs and fault_figures.json (default "
                    "runs/fault-figures-<timestamp>)")
    args = ap.parse_args(argv)
    out = args.out or Path("runs") / f"fault-figures-{time.strftime('%Y%m%d-%H%M%S')}"
    out.mkdir(parents=True, exist_ok=True)
    figures = {"command": " ".join(["python", "tools/fault_figures.py",
                                    *(argv if argv is not None else sys.argv[1:])])}
    if args.no_jam_reactions:
        import autopilot.mission.sequencer as sequencer

        sequencer.jam_target = lambda target, jammed, settings: target
        for name in ("aileron-jam", "rudder-jam"):
            _, log, s = _run(out, name)
            figures[name] = {"status": s["status"], "reason": s["reason"],
                             "t_end_s": float(log["t_s"][-1]), **jam_figures(log, s)}
        _report(figures, out)
        return 0
    m, log, s = _run(out, "engine-out")
    figures["engine-out"] = engine_figures(log, s, m)
    for name in ("aileron-jam", "rudder-jam"):
        _, log, s = _run(out, name)
        figures[name] = jam_figures(log, s)
    _, ref, _ = _run(out, "vt-nan", strip=True)
    for name in ("vt-nan", "psi-freeze", "solver"):
        _, log, s = _run(out, name)
        figures[name] = compare_figures(log, ref, s)
        if name == "solver":
            later = log["t_s"] >= 17.0 + 10.0  # 10 s after the solver fault
            figures[name]["from_10_s_after"] = {
                "max_abs_dh_m": float(np.max(np.abs(log["h_m"][later] - ref["h_m"][later]))),
                "max_abs_dpsi_deg": float(np.max(np.abs(wrap_180(
                    log["psi_deg"][later] - ref["psi_deg"][later]))))}
    for name in ("gps-lost", "pitot-freeze", "mag-bias"):   # on real sensors
        m, log, s = _run(out, name)
        figures[name] = real_sensor_figures(name, log, s, m.faults[0])
    _report(figures, out)
    return 0


def _report(figures: dict, out: Path) -> None:
    for name, fig in figures.items():
        if isinstance(fig, dict):
            print(f"{name}: " + ", ".join(f"{k} {v:.3g}" if isinstance(v, float) else
                                          f"{k} {v}" for k, v in fig.items()))
    (out / "fault_figures.json").write_text(json.dumps(figures, indent=2) + "\n")
    print(f"written: {out / 'fault_figures.json'}")


if __name__ == "__main__":
    sys.exit(main())
