"""Tune the gains of the ``pid`` baseline on its own tuning mission.

Reproducible: deterministic (no turbulence; the one random generator is seeded), real
JSBSim c172p in the loop through the project's flight runner (:func:`autopilot.flight.fly`), on
``missions/tuning/pid_tuning.yaml`` -- a mission that is NOT one of the compared ones
(50 m/s, climb 300 m, +60 deg heading, 20 deg bank, descent with a speed change).

Usage, from the repository root with the package installed (``pip install -e .``)::

    python tools/tune_pid.py            # tune, write pid_gains.yaml
    python tools/tune_pid.py --check    # score the gains in the file

Method (deterministic; about 70 s and 93 flights on one core):

1. **Analytic gate** (no flight): every candidate's closed loop is first checked on the
   controller's own linear model, :func:`closed_loop_poles`: the c172p model's Jacobians
   at its straight-and-level trim at 42, 45 and 50 m/s (the tuning mission's speeds),
   exact ZOH at dT = 0.5 s (``autopilot.control.mpc.linearize.discretize``), and the PID's own
   ``step`` linearized by central differences as the map (x_k, c_k) -> (u_k, c_k+1),
   both lateral modes (heading hold, bank hold).  A candidate is rejected (cost
   ``UNSTABLE_COST``, not flown) if any pole has |z| >= ``MAX_RADIUS`` or if an
   oscillatory pole with |arg z| > pi/2 (period under 4 steps, the step-to-step
   alternation of the old gains) has |z| > ``MAX_ALTERNATING_RADIUS``.
   Measured with this check (45 m/s, other loops mild): the pitch-attitude gain
   ``de_per_theta`` alone puts a real pole at z = -0.65 at 1.5 and at -1.13 at 2
   (the previous file had 4: a pole at -6.2, the 1.32/2.32 deg elevator chatter);
   unfiltered pitch-rate damping ``de_per_q_dps`` goes unstable at about 0.3 (the
   previous file had 1.0) and roll-rate damping ``da_per_p_dps`` at about 0.25
   (the previous file had 0.275: the aileron flipped on 99 % of steps); on the
   rudder, sideslip gain 1 with yaw damping 0.3 leaves an alternating dutch-roll pole
   at |z| = 0.92 at 50 m/s, and ``dr_per_beta`` 2 is unstable.  The roll
   subsidence (0.18 s) and the short period (5.9 rad/s) are faster than the 0.5 s
   hold, so rate damping cannot add damping there, only phase: a first-order filter
   on p, q, r (``rate_filter_tau_s``) roughly doubles the damping gain it tolerates.  The
   search box ``BOUNDS`` is set from these limits.
2. **Global start**: the hand-set defaults of :class:`autopilot.control.baselines.PIDGains`
   plus ``N_LHS`` Latin-hypercube samples in log-space over ``BOUNDS``
   (``numpy.random.default_rng(SEED)``); the stable ones are flown, the best kept.
3. **Coordinate refinement** in log-space from it: each sweep tries every gain
   multiplied and divided by a factor (sqrt 2, then 2**0.25, ...) clipped to
   ``BOUNDS`` and rounded to 4 significant digits, and keeps a change when it lowers
   the cost.  The design limits ``hdot_max_mps``, ``phi_max_deg`` and
   ``theta_max_dev_deg`` are not tuned (they are choices, not gains: left free, a
   tuner would simply raise them).

Cost (lower is better), summed over the legs of the tuning mission, over every
control step of duration dT::

    J = sum dT * [ c(e_vt / 1 m/s) + c(e_h / 10 m) + c(e_psi / 5 deg)  (heading legs)
                 + c(e_phi / 2 deg) (bank legs) + c(beta / 1 deg) ],  c(z) = min(|z|, 3)^2
        + BANK_WEIGHT * sum dT * (max(0, |phi| - phi_max_deg - 5 deg) / 1 deg)^2  (all legs)
        + EFFORT_WEIGHT * sum_j sum_k |du_jk| / (udot_max_j * dT)
        + CHATTER_WEIGHT * sum_j sum_k (d2u_jk / (udot_max_j * dT))^2   (surfaces)
        + 1e6 if the flight did not complete

d2u is the second difference of a surface (u_k+1 - 2 u_k + u_k-1): zero for a ramp,
four times the rate bound squared for an every-step flip at the rate bound, so the
chatter term punishes alternation far more than purposeful motion.

Only the states each leg holds (Q > 0) count.  The error is capped at 3 scales
(``ERROR_CAP``) so that the unavoidable part of a step (flying 300 m at the climb-rate
limit) does not drown the approach and the hold, which the gains do decide.  Bound and
rate-bound violations are impossible by construction (the PID limits its own outputs).
"""

from __future__ import annotations

import argparse
import functools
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
#: weight of the squared second differences of the surfaces (chatter)
CHATTER_WEIGHT = 2.0
#: cost of a flight that did not complete
INCOMPLETE_COST = 1e6
#: cost of a candidate the analytic gate rejects (not flown)
UNSTABLE_COST = 1e7
#: analytic gate: largest pole radius, and largest radius of a pole with |arg z| > pi/2
MAX_RADIUS = 0.995
MAX_ALTERNATING_RADIUS = 0.6
#: trims the gate checks, m/s (the tuning mission's speeds)
GATE_SPEEDS_MPS = (42.0, 45.0, 50.0)
#: search box of the tuned gains (log-space); the damping gains' upper ends come from
#: the discrete-time stability limits measured with closed_loop_poles (module docstring)
BOUNDS = {
    "thtl_per_mps": (0.01, 0.3), "thtl_per_m": (0.001, 0.05),
    "hdot_per_h_per_s": (0.05, 0.5), "theta_deg_per_hdot_mps": (0.2, 3.0),
    "theta_deg_per_m": (0.02, 1.0), "de_per_theta": (0.2, 1.2),
    "de_per_q_dps": (0.01, 0.3), "de_turn_deg": (1.0, 10.0),
    "phi_per_psi": (0.3, 3.0), "da_per_phi": (0.05, 0.6), "da_per_phi_s": (0.005, 0.2),
    "da_per_p_dps": (0.01, 0.3), "dr_per_beta": (0.05, 1.5), "dr_per_beta_s": (0.01, 0.5),
    "dr_per_r_dps": (0.02, 0.6), "rate_filter_tau_s": (0.1, 1.5),
}
#: Latin-hypercube samples of the global start, and the seed of their generator
N_LHS = 64
SEED = 8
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
        Log columns (:func:`autopilot.record.log.read_log`).
    complete : bool
    phi_max_deg : float
        The PID's bank limit (the bank-excess term starts 5 deg beyond it).

    Returns
    -------
    float
        The cost J.
    dict
        Its terms: one per (state column) and ``bank_excess``, ``effort``, ``chatter``,
        ``incomplete``.
    """
    from autopilot.core.states import INPUT_NAMES, wrap_180
    from autopilot.mission import STATE_KEY_OF, setpoint_column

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
                err = wrap_180(err)
            z = np.minimum(np.abs(err) / ERROR_SCALE[col], ERROR_CAP)
            terms[col] = terms.get(col, 0.0) + float(dt * np.sum(z ** 2))
    phi_lim = phi_max_deg + BANK_MARGIN_DEG
    excess = np.maximum(0.0, np.abs(data["phi_deg"]) - phi_lim)
    terms["bank_excess"] = BANK_WEIGHT * float(dt * np.sum(excess ** 2))
    u = np.column_stack([data[c] for c in ("thtl", "de_deg", "da_deg", "dr_deg")])
    du = np.abs(np.diff(u, axis=0))
    step = np.asarray(mission.settings.udot_max, dtype=float) * dt
    terms["effort"] = EFFORT_WEIGHT * float(np.sum(du / step[: len(INPUT_NAMES)]))
    d2u = np.diff(u[:, 1:], n=2, axis=0) / step[1:len(INPUT_NAMES)]
    terms["chatter"] = CHATTER_WEIGHT * float(np.sum(d2u ** 2))
    terms["incomplete"] = 0.0 if complete else INCOMPLETE_COST
    return float(sum(terms.values())), terms


def _kept_states(lateral: str) -> list[int]:
    """State indices kept in the closed-loop analysis: all but xN, yE (and psi in bank hold).

    Nothing feeds back on them; each would only add a pole at z = 1.
    """
    from autopilot.core.states import NX, PSI, XN, YE

    drop = (XN, YE) if lateral == "heading" else (XN, YE, PSI)
    return [i for i in range(NX) if i not in drop]


@functools.lru_cache(maxsize=16)
def linear_plant(vt_mps: float, h_m: float, dt_s: float):
    """The c172p model's trim at (vt, h) and its exact-ZOH discretization at ``dt_s``
    (cached).

    Returns
    -------
    x0 : (12,) array
    u0 : (4,) array
    Ad : (12, 12) array
    Bd : (12, 4) array
    """
    from autopilot.control.mpc.linearize import discretize
    from autopilot.model import model_for

    model = model_for("c172p")
    x0, u0 = model.trim(vt_mps=vt_mps, h_m=h_m)
    x0, u0 = np.asarray(x0, dtype=float), np.asarray(u0, dtype=float)
    A, B = model.jacobians(x0, u0)
    Ad, Bd, _ = discretize(A[None], B[None], dt_s)
    return x0, u0, Ad[0], Bd[0]


def closed_loop_poles(gains, vt_mps: float = 45.0, h_m: float = 1000.0,
                      dt_s: float = 0.5, lateral: str = "heading") -> np.ndarray:
    """Poles of the PID closed loop on the controller's own linear model, in the z-plane.

    The plant is the c172p's :class:`autopilot.model.AircraftModel` linearized at its
    straight-and-level trim (``jacobians``) and discretized with the exact zero-order
    hold at ``dt_s`` (:func:`autopilot.control.mpc.linearize.discretize`), the hold the flight
    runner applies.
    The controller is :class:`autopilot.control.baselines.pid.PIDAutopilot` itself: one
    ``step`` is the map (x_k, c_k) -> (u_k, c_k+1) with c its integrators and rate
    filters (``controller_state``), linearized by central differences at the trim
    (inside the bounds and rate bounds, so the limits are inactive).  The closed loop
    is then x_k+1 = Ad x_k + Bd u_k, c_k+1 = C(x_k, c_k): every loop at once (airspeed,
    altitude, pitch, heading or bank, rudder), with xN and yE (and psi in bank hold)
    left out.

    Parameters
    ----------
    gains : PIDGains
    vt_mps, h_m : float
        The trim.
    dt_s : float
        Control period (the ZOH), s.
    lateral : {"heading", "bank"}
        Which lateral outer loop is closed: heading hold or wings-level bank hold.

    Returns
    -------
    ndarray of complex
        The closed-loop eigenvalues (10 aircraft states, 9 in bank hold, + 7
        controller states).
    """
    from autopilot.control.baselines.pid import PIDAutopilot
    from autopilot.control.mpc import MPCSettings, Target
    from autopilot.core.states import BETA, NX, PHI, PSI, VT, H

    x0, u0, Ad, Bd = linear_plant(float(vt_mps), float(h_m), float(dt_s))
    q = np.zeros(NX)
    q[[VT, H, BETA]] = (10.0, 10.0, 1.0)
    q[PSI if lateral == "heading" else PHI] = 1.0
    tgt = Target(x_sp=x0.copy(), q=q)
    pid = PIDAutopilot(MPCSettings(dt_s=dt_s), gains)
    pid.step(x0, u0, tgt)                      # engage at the trim
    c0 = pid.controller_state()
    keep = _kept_states(lateral)
    nx, nc = len(keep), c0.size

    def ctrl(z):
        x = x0.copy()
        x[keep] += z[:nx]
        pid.set_controller_state(c0 + z[nx:])
        u, _ = pid.step(x, u0, tgt)
        return np.concatenate([u, pid.controller_state()])

    n = nx + nc
    jac = np.empty((4 + nc, n))
    for j in range(n):
        dz = np.zeros(n)
        dz[j] = 1e-6
        jac[:, j] = (ctrl(dz) - ctrl(-dz)) / 2e-6
    K, C = jac[:4], jac[4:]
    M = np.zeros((n, n))
    M[:nx, :nx] = Ad[np.ix_(keep, keep)]
    M[:nx] += Bd[keep] @ K
    M[nx:] = C
    return np.linalg.eigvals(M)


def pole_margins(poles) -> dict:
    """Summary of closed-loop z-plane poles: ``radius`` and ``alternating_radius``.

    ``radius`` is the spectral radius (>= 1: unstable).  ``alternating_radius`` is the
    largest |z| among poles with |arg z| > pi/2, i.e. oscillating with a period shorter
    than 4 control steps; a real pole near -1 is the sign-flip-every-step chatter.
    """
    poles = np.asarray(poles)
    alt = poles[np.abs(np.angle(poles)) > math.pi / 2]
    return {"radius": float(np.max(np.abs(poles))),
            "alternating_radius": float(np.max(np.abs(alt))) if alt.size else 0.0}


def gate(gains) -> dict:
    """The analytic gate of a candidate (module docstring, step 1).

    Returns
    -------
    dict
        ``ok`` (bool), and the worst ``radius`` and ``alternating_radius`` over
        :data:`GATE_SPEEDS_MPS` and both lateral modes.
    """
    worst = {"radius": 0.0, "alternating_radius": 0.0}
    for vt in GATE_SPEEDS_MPS:
        for lateral in ("heading", "bank"):
            m = pole_margins(closed_loop_poles(gains, vt_mps=vt, lateral=lateral))
            worst = {k: max(worst[k], m[k]) for k in worst}
    worst["ok"] = (worst["radius"] < MAX_RADIUS
                   and worst["alternating_radius"] <= MAX_ALTERNATING_RADIUS)
    return worst


def evaluate(mission, gains, work_dir: Path) -> tuple[float, dict]:
    """Fly the tuning mission with ``gains`` and score it (see :func:`flight_cost`)."""
    from autopilot.control.baselines.pid import PIDAutopilot
    from autopilot.flight import fly
    from autopilot.record.log import read_log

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


def clip_gain(name: str, value: float) -> float:
    """Clip a gain to its search box :data:`BOUNDS` and round it (:func:`round_gain`)."""
    lo, hi = BOUNDS[name]
    return round_gain(min(max(value, lo), hi))


def latin_hypercube(n: int, names, seed: int = SEED) -> list[dict]:
    """``n`` Latin-hypercube samples in log-space over :data:`BOUNDS` (deterministic).

    Every gain's range is cut into ``n`` equal log-intervals; each sample takes one
    interval per gain (a random permutation per gain) and a random point inside it,
    all from ``numpy.random.default_rng(seed)``.
    """
    rng = np.random.default_rng(seed)
    cols = {}
    for name in names:
        lo, hi = (math.log(b) for b in BOUNDS[name])
        strata = (rng.permutation(n) + rng.uniform(size=n)) / n
        cols[name] = [clip_gain(name, math.exp(lo + z * (hi - lo))) for z in strata]
    return [{name: cols[name][i] for name in names} for i in range(n)]


def tune(mission, start, sweeps: int = 3, n_lhs: int = N_LHS, log=print):
    """Gate, global Latin-hypercube start, coordinate refinement (module docstring).

    Parameters
    ----------
    mission : autopilot.mission.Mission
    start : autopilot.control.baselines.PIDGains
        The hand-set gains, scored beside the Latin-hypercube samples.
    sweeps : int
        Coordinate sweeps; the factor starts at sqrt 2 and is square-rooted each sweep.
    n_lhs : int
        Latin-hypercube samples of the global start.
    log : callable
        Progress messages.

    Returns
    -------
    gains : PIDGains
    cost : float
    terms : dict
    counts : dict
        ``flown`` (flights) and ``rejected`` (candidates the analytic gate refused).
    """
    from autopilot.control.baselines.pid import PIDGains

    names = [n for n in PIDGains.names() if n not in FIXED]
    base = start.to_dict()
    counts = {"flown": 0, "rejected": 0}
    with tempfile.TemporaryDirectory(prefix="tune-pid-") as tmp:

        def score(g):
            gains = PIDGains(**g)
            if not gate(gains)["ok"]:
                counts["rejected"] += 1
                return UNSTABLE_COST, {"unstable": UNSTABLE_COST}
            counts["flown"] += 1
            return evaluate(mission, gains, Path(tmp) / f"e{counts['flown']}")

        best = {**base, **{n: clip_gain(n, base[n]) for n in names}}
        best_cost, best_terms = score(best)
        log(f"start (hand-set): J = {best_cost:.2f}")
        for i, sample in enumerate(latin_hypercube(n_lhs, names)):
            trial = {**base, **sample}
            c, terms = score(trial)
            if c < best_cost - 1e-9:
                best, best_cost, best_terms = trial, c, terms
                log(f"latin hypercube sample {i}: J = {c:.2f}")
        log(f"global start: J = {best_cost:.2f} ({counts['flown']} flown, "
            f"{counts['rejected']} rejected by the gate)")
        factor = math.sqrt(2.0)
        for sweep in range(sweeps):
            improved = False
            for name in names:
                for f in (factor, 1.0 / factor):
                    trial = dict(best)
                    trial[name] = clip_gain(name, best[name] * f)
                    if trial[name] == best[name]:
                        continue
                    c, terms = score(trial)
                    if c < best_cost - 1e-9:
                        best, best_cost, best_terms, improved = trial, c, terms, True
                        log(f"sweep {sweep + 1} factor {factor:.3f}: {name} -> "
                            f"{trial[name]:.4g}, J = {c:.2f}")
                        break
            if not improved:
                log(f"sweep {sweep + 1} factor {factor:.3f}: no improvement")
            factor = math.sqrt(factor)
        return PIDGains(**best), best_cost, best_terms, counts


def write_gains(path: Path, gains, cost: float, terms: dict, counts: dict, sweeps: int,
                n_lhs: int, wall_s: float) -> None:
    """Write ``pid_gains.yaml``: the gains, how they were obtained, their pole margins."""
    header = (
        "# Gains of the `pid` baseline (autopilot/control/baselines/pid.py), user units in the\n"
        "# names. WRITTEN BY tools/tune_pid.py -- do not edit by hand; reproduce with\n"
        "#   python tools/tune_pid.py   (from the repository root, package installed)\n"
        "# (deterministic: analytic pole gate, seeded Latin-hypercube start, coordinate\n"
        "# refinement on missions/tuning/pid_tuning.yaml, real JSBSim c172p in the loop).\n")
    margins = gate(gains)
    doc = {
        "tool": "tools/tune_pid.py",
        "tuning_mission": str(TUNING_MISSION.relative_to(REPO)),
        "method": f"analytic gate (closed-loop z-poles on the c172p model, exact ZOH at dT: "
                  f"radius < {MAX_RADIUS}, alternating radius <= {MAX_ALTERNATING_RADIUS} "
                  f"at {', '.join(f'{v:g}' for v in GATE_SPEEDS_MPS)} m/s); hand-set start "
                  f"+ {n_lhs} Latin-hypercube samples (seed {SEED}) in log-space over "
                  f"BOUNDS; {sweeps} coordinate sweeps, factor sqrt 2 then square-rooted; "
                  "design limits fixed: " + ", ".join(FIXED),
        "flights": counts["flown"],
        "rejected_by_gate": counts["rejected"],
        "wall_s": round(wall_s, 1),
        "cost": round(cost, 4),
        "cost_terms": {k: round(v, 4) for k, v in terms.items()},
        "poles": {"radius": round(margins["radius"], 4),
                  "alternating_radius": round(margins["alternating_radius"], 4)},
        "gains": gains.to_dict(),
    }
    path.write_text(header + yaml.safe_dump(doc, sort_keys=False))


def main(argv=None) -> int:
    """Command line; returns the exit code."""
    from autopilot.control.baselines.pid import DEFAULT_GAINS_FILE, PIDGains
    from autopilot.mission import load_mission

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sweeps", type=int, default=3, help="coordinate sweeps (3)")
    ap.add_argument("--lhs", type=int, default=N_LHS,
                    help=f"Latin-hypercube samples of the global start ({N_LHS})")
    ap.add_argument("--out", type=Path, default=DEFAULT_GAINS_FILE,
                    help=f"gains file to write (default {DEFAULT_GAINS_FILE})")
    ap.add_argument("--check", action="store_true",
                    help="only score the gains in --out on the tuning mission, and gate them")
    args = ap.parse_args(argv)
    mission = load_mission(TUNING_MISSION)
    if args.check:
        gains = PIDGains.load(args.out)
        with tempfile.TemporaryDirectory(prefix="tune-pid-") as tmp:
            cost, terms = evaluate(mission, gains, Path(tmp) / "check")
        m = gate(gains)
        print(f"{args.out}: J = {cost:.4f}  " + "  ".join(
            f"{k} {v:.3f}" for k, v in terms.items()))
        print(f"poles: radius {m['radius']:.4f}, alternating radius "
              f"{m['alternating_radius']:.4f}: {'passes' if m['ok'] else 'FAILS'} the gate")
        return 0
    t0 = time.perf_counter()
    gains, cost, terms, counts = tune(mission, PIDGains(), sweeps=args.sweeps,
                                      n_lhs=args.lhs)
    wall = time.perf_counter() - t0
    write_gains(args.out, gains, cost, terms, counts, args.sweeps, args.lhs, wall)
    print(f"J = {cost:.4f} after {counts['flown']} flights ({counts['rejected']} candidates "
          f"rejected by the gate) in {wall:.0f} s; wrote {args.out}")
    for k, v in gains.to_dict().items():
        print(f"  {k:<24} {v:.6g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
