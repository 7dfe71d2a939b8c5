"""Tune the gains of the ``pid`` baseline on its own tuning mission (issue 8).

Reproducible: deterministic (no turbulence, no random numbers), real JSBSim c172p in
the loop through the project's flight runner (:func:`autopilot.flight.fly`), on
``missions/tuning/pid_tuning.yaml`` -- a mission that is NOT one of the compared ones
(50 m/s, climb 300 m, +60 deg heading, 20 deg bank, descent with a speed change).

Usage::

    /work/venv/bin/python tools/tune_pid.py            # tune, write pid_gains.yaml
    /work/venv/bin/python tools/tune_pid.py --check    # score the gains in the file

Method: coordinate search in log-space from the hand-set starting gains of
:class:`autopilot.baselines.PIDGains` (its dataclass defaults).  Each sweep tries every
gain multiplied and divided by a factor (2, then sqrt 2, then 2**0.25, ...), rounded to
4 significant digits, and keeps a change when it lowers the cost.  The design limits
``hdot_max_mps``, ``phi_max_deg`` and ``theta_max_dev_deg`` are not tuned (they are
choices, not gains: left free, a tuner would simply raise them).

Cost (lower is better), summed over the legs of the tuning mission, over every
control step of duration dT::

    J = sum dT * [ c(e_vt / 1 m/s) + c(e_h / 10 m) + c(e_psi / 5 deg)  (heading legs)
                 + c(e_phi / 2 deg) (bank legs) + c(beta / 1 deg) ],  c(z) = min(|z|, 3)^2
        + BANK_WEIGHT * sum dT * (max(0, |phi| - phi_max_deg - 5 deg) / 1 deg)^2  (all legs)
        + EFFORT_WEIGHT * sum_j sum_k |du_jk| / (udot_max_j * dT)
        + 1e6 if the flight did not complete

Only the states each leg holds (Q > 0) count.  The error is capped at 3 scales
(``ERROR_CAP``) so that the unavoidable part of a step (flying 300 m at the climb-rate
limit) does not drown the approach and the hold, which the gains do decide.  Bound and
rate-bound violations are impossible by construction (the PID limits its own outputs).
"""

from __future__ import annotations

import argparse
import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

REPO = Path(__file__).resolve().parent.parent
TUNING_MISSION = REPO / "missions" / "tuning" / "pid_tuning.yaml"

#: error scales of the cost, in user units (documented in the module docstring)
ERROR_SCALE = {"vt_mps": 1.0, "h_m": 10.0, "psi_deg": 5.0, "phi_deg": 2.0,
               "beta_deg": 1.0}
#: normalized errors beyond this many scales cost the same
ERROR_CAP = 3.0
#: weight of banking beyond the PID's own bank limit + 5 deg (a roll limit cycle)
BANK_WEIGHT = 10.0
BANK_MARGIN_DEG = 5.0
#: weight of the control effort term (per rate-limited step of movement)
EFFORT_WEIGHT = 0.5
#: cost of a flight that did not complete
INCOMPLETE_COST = 1e6
#: gains are tuned on a grid of this many significant digits
SIGNIFICANT_DIGITS = 4
#: design limits, not tuned
FIXED = ("hdot_max_mps", "phi_max_deg", "theta_max_dev_deg")


def flight_cost(mission, data: dict, complete: bool,
                phi_max_deg: float = 30.0) -> tuple[float, dict]:
    """The tuning cost of one flight log.

    Parameters
    ----------
    mission : autopilot.mission.Mission
    data : dict
        Log columns (:func:`autopilot.flightlog.read_log`).
    complete : bool
    phi_max_deg : float
        The PID's bank limit (the bank-excess term starts 5 deg beyond it).

    Returns
    -------
    float
        The cost J.
    dict
        Its terms: one per (state column) and ``effort``, ``incomplete``.
    """
    from autopilot.mission import STATE_KEY_OF, setpoint_column
    from autopilot.states import INPUT_NAMES

    dt = mission.settings.dt_s
    terms: dict[str, float] = {}
    for i, leg in enumerate(mission.legs):
        idx = data["leg"] == i
        for n in leg.held_states:
            if leg.q.get(n, 0.0) <= 0:
                continue
            col = STATE_KEY_OF[n]
            err = data[col][idx] - data[setpoint_column(n)][idx]
            if n == "psi":
                err = (err + 180.0) % 360.0 - 180.0
            z = np.minimum(np.abs(err) / ERROR_SCALE[col], ERROR_CAP)
            terms[col] = terms.get(col, 0.0) + float(dt * np.sum(z ** 2))
    phi_lim = phi_max_deg + BANK_MARGIN_DEG
    excess = np.maximum(0.0, np.abs(data["phi_deg"]) - phi_lim)
    terms["bank_excess"] = BANK_WEIGHT * float(dt * np.sum(excess ** 2))
    u = np.column_stack([data[c] for c in ("thtl", "de_deg", "da_deg", "dr_deg")])
    du = np.abs(np.diff(u, axis=0))
    step = np.asarray(mission.settings.udot_max, dtype=float) * dt
    terms["effort"] = EFFORT_WEIGHT * float(np.sum(du / step[: len(INPUT_NAMES)]))
    terms["incomplete"] = 0.0 if complete else INCOMPLETE_COST
    return float(sum(terms.values())), terms


def evaluate(mission, gains, work_dir: Path) -> tuple[float, dict]:
    """Fly the tuning mission with ``gains`` and score it (see :func:`flight_cost`)."""
    from autopilot.baselines.pid import PIDAutopilot
    from autopilot.flight import fly
    from autopilot.flightlog import read_log

    ctl = PIDAutopilot(mission.settings, gains)
    res = fly(mission, work_dir, controller=ctl, plots=False)
    data = read_log(work_dir / "flight.csv")
    return flight_cost(mission, data, res.status == "complete", gains.phi_max_deg)


def round_gain(value: float) -> float:
    """Round a gain to ``SIGNIFICANT_DIGITS`` significant digits.

    Every candidate is rounded BEFORE it is flown, so the gains written to the file are
    exactly the ones that were scored (the closed loop is rate-limited, hence not
    smooth in the gains: a 1e-6 change can move J measurably).
    """
    return float(f"{value:.{SIGNIFICANT_DIGITS}g}")


def tune(mission, start, sweeps: int = 4, log=print):
    """Coordinate search in log-space (see the module docstring).

    Parameters
    ----------
    mission : autopilot.mission.Mission
    start : autopilot.baselines.PIDGains
    sweeps : int
        Number of sweeps; the factor starts at 2 and is square-rooted each sweep.
    log : callable
        Progress messages.

    Returns
    -------
    gains : PIDGains
    cost : float
    terms : dict
    n_eval : int
    """
    from autopilot.baselines.pid import PIDGains

    names = [n for n in PIDGains.names() if n not in FIXED]
    best = start.to_dict()
    with tempfile.TemporaryDirectory(prefix="tune-pid-") as tmp:
        counter = [0]

        def score(g):
            counter[0] += 1
            return evaluate(mission, PIDGains(**g), Path(tmp) / f"e{counter[0]}")

        best_cost, best_terms = score(best)
        log(f"start: J = {best_cost:.2f}")
        factor = 2.0
        for sweep in range(sweeps):
            improved = False
            for name in names:
                for f in (factor, 1.0 / factor):
                    trial = dict(best)
                    trial[name] = round_gain(best[name] * f)
                    c, terms = score(trial)
                    if c < best_cost - 1e-9:
                        best, best_cost, best_terms, improved = trial, c, terms, True
                        log(f"sweep {sweep + 1} factor {factor:.3f}: {name} -> "
                            f"{trial[name]:.4g}, J = {c:.2f}")
                        break
            if not improved:
                log(f"sweep {sweep + 1} factor {factor:.3f}: no improvement")
            factor = math.sqrt(factor)
        return PIDGains(**best), best_cost, best_terms, counter[0]


def write_gains(path: Path, gains, cost: float, terms: dict, n_eval: int, sweeps: int,
                wall_s: float) -> None:
    """Write ``pid_gains.yaml``: the gains and how they were obtained."""
    header = (
        "# Gains of the `pid` baseline (autopilot/baselines/pid.py), user units in the\n"
        "# names. WRITTEN BY tools/tune_pid.py -- do not edit by hand; reproduce with\n"
        "#   /work/venv/bin/python tools/tune_pid.py\n"
        "# (deterministic: coordinate search in log-space on\n"
        "# missions/tuning/pid_tuning.yaml, real JSBSim c172p in the loop).\n")
    doc = {
        "tool": "tools/tune_pid.py",
        "tuning_mission": str(TUNING_MISSION.relative_to(REPO)),
        "method": f"coordinate search in log-space, {sweeps} sweeps, factor 2 then "
                  "square-rooted each sweep; design limits fixed: " + ", ".join(FIXED),
        "evaluations": n_eval,
        "wall_s": round(wall_s, 1),
        "cost": round(cost, 4),
        "cost_terms": {k: round(v, 4) for k, v in terms.items()},
        "gains": gains.to_dict(),
    }
    path.write_text(header + yaml.safe_dump(doc, sort_keys=False))


def main(argv=None) -> int:
    """Command line; returns the exit code."""
    from autopilot.baselines.pid import DEFAULT_GAINS_FILE, PIDGains
    from autopilot.mission import load_mission

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sweeps", type=int, default=4, help="coordinate-search sweeps (4)")
    ap.add_argument("--out", type=Path, default=DEFAULT_GAINS_FILE,
                    help=f"gains file to write (default {DEFAULT_GAINS_FILE})")
    ap.add_argument("--check", action="store_true",
                    help="only score the gains in --out on the tuning mission")
    args = ap.parse_args(argv)
    mission = load_mission(TUNING_MISSION)
    if args.check:
        gains = PIDGains.load(args.out)
        with tempfile.TemporaryDirectory(prefix="tune-pid-") as tmp:
            cost, terms = evaluate(mission, gains, Path(tmp) / "check")
        print(f"{args.out}: J = {cost:.4f}  " + "  ".join(
            f"{k} {v:.3f}" for k, v in terms.items()))
        return 0
    t0 = time.perf_counter()
    gains, cost, terms, n_eval = tune(mission, PIDGains(), sweeps=args.sweeps)  # from defaults
    wall = time.perf_counter() - t0
    write_gains(args.out, gains, cost, terms, n_eval, args.sweeps, wall)
    print(f"J = {cost:.4f} after {n_eval} flights in {wall:.0f} s; wrote {args.out}")
    for k, v in gains.to_dict().items():
        print(f"  {k:<24} {v:.6g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
