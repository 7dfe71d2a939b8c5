"""The invariants every flight must keep, whatever its geometry (docs/explore.md).

:func:`judge_run` reads a run directory (``flight.csv``, ``summary.json``) and the
mission it flew, and returns one :class:`Verdict` per invariant that applies:

``fly_away``
    a loiter leg never further from its centre than D + 4R (D the distance at the
    leg's start, R the radius); a goto leg never further from the segment between
    where it started and its point than 4 turn radii at the leg's ground speed and
    bank limit, plus :data:`TRACK_SLACK_M`;
``goto_reached``
    a goto leg ends at its point (``turn`` or ``waypoint``), within
    (L + 2 pi r) / (V - W) + :data:`GOTO_ALLOWANCE_S` of its start (L the distance to
    the point, r the turn radius, V the airspeed, W the wind speed);
``loiter_captured``
    from (D + 2R) / V + 150 s after the leg's start to its end the aircraft stays
    within :data:`CAPTURE_TOL_M` of the circle and circles the asked way;
``bank``
    |phi| within the leg's soft bank bound plus :data:`BANK_SLACK_DEG` (for its first
    :data:`BANK_TRANSITION_S`, the larger of that, the leg before's and the bank it
    began in);
``speed``
    the airspeed above :data:`STALL_MARGIN` times the stall speed and at most
    :data:`SPEED_TOP_SHARE` of the maximum operating speed (Vmo/Mmo, Vno; else the
    envelope's top) at the altitude flown, alpha under the stall angle;
``setpoints_reached``
    a set-point leg long enough for its changes (:func:`setpoint_time_s`) ends with
    its altitude, airspeed, heading and bank within :data:`SETPOINT_TOL`;
``fallbacks``
    QP fallbacks on at most 5 % of the steps and never more than 6 in a row.

Each verdict carries its figure and limit in the units of the log, so a report can
say how far a run was from the line.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from autopilot.apps.explore.generate import Envelope, capture_bound_s, setpoint_time_s
from autopilot.core.states import STATE_INDEX, wrap_180
from autopilot.guidance.turns import turn_radius_m
from autopilot.mission import Mission
from autopilot.mission.legs import Goto, Loiter
from autopilot.mission.targets import route_bank_limit
from autopilot.model.airspeed import top_speed
from autopilot.record.log import read_log

#: a goto leg's corridor beyond 4 turn radii, m
TRACK_SLACK_M = 200.0
#: a goto leg's time beyond its distance and one full turn at the slowest ground speed
GOTO_ALLOWANCE_S = 90.0
#: a captured loiter keeps within this of its circle, m (the loiter capture floor)
CAPTURE_TOL_M = 25.0
#: the bank may pass the soft bound by this much, deg
BANK_SLACK_DEG = 3.0
#: how long into a leg the leg before's bank bound still holds (the roll it began), s
BANK_TRANSITION_S = 3.0
#: the least airspeed, as a multiple of the stall speed
STALL_MARGIN = 1.1
#: the most, as a share of the maximum operating speed at the altitude (a gust's
#: margin over the limit set points are held to)
SPEED_TOP_SHARE = 1.05
#: a set-point leg's end: altitude m, airspeed m/s, heading and bank deg
SETPOINT_TOL = {"h": 15.0, "vt": 2.0, "psi": 3.0, "phi": 3.0}
#: a fallback storm: more than this share of the steps, or a run longer than this
FALLBACK_SHARE, FALLBACK_RUN = 0.05, 6
#: the invariants, in the order they are reported
INVARIANTS = ("fly_away", "goto_reached", "loiter_captured", "bank", "speed",
              "setpoints_reached", "fallbacks")


@dataclass(frozen=True)
class Verdict:
    """One invariant judged on one leg (``leg`` None: the whole flight).

    Attributes
    ----------
    invariant : str
    leg : int or None
    ok : bool
    figure, limit : float
        What was measured and the line it must keep (units in ``detail``).
    detail : str
        One line a person reads.
    """

    invariant: str
    leg: int | None
    ok: bool
    figure: float
    limit: float
    detail: str

    def as_dict(self) -> dict:
        """Plain data for ``results.csv`` and ``summary.json``."""
        return {"invariant": self.invariant, "leg": self.leg, "ok": self.ok,
                "figure": self.figure, "limit": self.limit, "detail": self.detail}


def _verdict(invariant, leg, figure, limit, detail, below=True) -> Verdict:
    """ok when ``figure`` is finite and on the right side of ``limit``."""
    figure, limit = float(figure), float(limit)
    ok = math.isfinite(figure) and (figure <= limit if below else figure >= limit)
    return Verdict(invariant, leg, bool(ok), figure, limit, detail)


class _Run:
    """A flown run's columns, per leg."""

    def __init__(self, mission: Mission, run_dir):
        run_dir = Path(run_dir)
        self.mission = mission
        self.log = read_log(run_dir / "flight.csv")
        self.summary = json.loads((run_dir / "summary.json").read_text(encoding="utf-8"))
        self.legs = self.summary.get("legs", [])
        self.wind = np.asarray(mission.initial.wind_ned_mps[:2], dtype=float)
        self.w = float(np.hypot(*self.wind))

    def rows(self, i: int) -> np.ndarray:
        """Indices of leg ``i``'s rows."""
        leg = np.asarray(self.log["leg"], dtype=float)
        return np.flatnonzero(leg == i)

    def col(self, name: str, idx) -> np.ndarray:
        return np.asarray(self.log[name], dtype=float)[idx]

    def p(self, idx) -> np.ndarray:
        return np.column_stack([self.col("xN_m", idx), self.col("yE_m", idx)])

    def vt_sp(self, i: int) -> float:
        return float(self.mission.legs[i].setpoints.get("vt", self.mission.initial.vt_mps))

    def turn_r(self, i: int) -> float:
        limit, _ = route_bank_limit(self.mission.legs[i], self.mission.settings)
        return turn_radius_m(self.vt_sp(i) + self.w, limit)


def _segment_distance(P, a, b) -> np.ndarray:
    ab = b - a
    L2 = float(ab @ ab)
    s = np.clip(((P - a) @ ab) / L2, 0.0, 1.0) if L2 > 0 else np.zeros(len(P))
    return np.hypot(*(P - (a + s[:, None] * ab)).T)


def _goto(run: _Run, i: int, idx) -> list:
    leg, rec = run.mission.legs[i], run.legs[i]
    P = run.p(idx)
    a, b = P[0], np.asarray(leg.route.point, dtype=float)
    r = run.turn_r(i)
    far = float(np.max(_segment_distance(P, a, b)))
    out = [_verdict("fly_away", i, far, 4.0 * r + TRACK_SLACK_M,
                    f"{far:.0f} m from the track's segment (limit 4 turn radii "
                    f"{4 * r:.0f} m + {TRACK_SLACK_M:.0f})")]
    vg = max(run.vt_sp(i) - run.w, 1.0)
    bound = (float(np.hypot(*(b - a))) + 2.0 * math.pi * r) / vg + GOTO_ALLOWANCE_S
    reached = rec.get("ended_by") in ("turn", "waypoint")
    took = float(rec.get("duration_s", math.nan)) if reached else math.inf
    out.append(_verdict("goto_reached", i, took, bound,
                        f"reached in {took:.1f} s (bound {bound:.0f} s)" if reached else
                        f"ended by {rec.get('ended_by')}, point not reached"))
    return out


def _loiter(run: _Run, i: int, idx) -> list:
    lo = run.mission.legs[i].route
    c, R, turn = np.asarray(lo.point, dtype=float), float(lo.radius_m), int(lo.turn)
    t = run.col("t_s", idx)
    d = run.p(idx) - c
    r = np.hypot(d[:, 0], d[:, 1])
    out = [_verdict("fly_away", i, float(np.max(r)), r[0] + 4.0 * R,
                    f"{np.max(r):.0f} m from the centre (limit D + 4R = "
                    f"{r[0]:.0f} + {4 * R:.0f})")]
    t_cap = t[0] + capture_bound_s(r[0], R, max(run.vt_sp(i) - run.w, 1.0))
    late = t >= t_cap
    if np.count_nonzero(late) < 20:        # the leg ended before it is judged
        return out
    theta = np.unwrap(np.arctan2(d[late, 1], d[late, 0]))
    swept = turn * (theta[-1] - theta[0])
    expected = (t[late][-1] - t[late][0]) * max(run.vt_sp(i) - run.w, 1.0) / R
    off = float(np.max(np.abs(r[late] - R)))
    if swept < 0.5 * expected:
        return out + [Verdict("loiter_captured", i, False, off, CAPTURE_TOL_M,
                              f"circling the wrong way or not at all from "
                              f"{t_cap - t[0]:.0f} s (swept {math.degrees(swept):.0f} deg "
                              f"the asked way, expected ~{math.degrees(expected):.0f})")]
    return out + [_verdict("loiter_captured", i, off, CAPTURE_TOL_M,
                           f"within {off:.1f} m of the circle from {t_cap - t[0]:.0f} s "
                           f"(limit {CAPTURE_TOL_M:.0f} m)")]


def _bank_bound_deg(run: _Run, i: int) -> float:
    """Leg ``i``'s soft bank bound, deg: a route leg's from ``summary.json``, else the
    leg's or the mission's bank bound (the bank limit), at least a bank set point + 5."""
    rec = (run.legs[i].get("route") or {}) if i < len(run.legs) else {}
    bound = rec.get("bank_bound_deg")
    if bound is not None:
        return float(bound)
    leg = run.mission.legs[i]
    k = STATE_INDEX["phi"]
    lo, hi = leg.x_bounds.get("phi", (run.mission.settings.x_min[k],
                                      run.mission.settings.x_max[k]))
    hi = max(abs(lo), abs(hi))
    if not math.isfinite(hi):
        hi, _ = route_bank_limit(leg, run.mission.settings)
    bound = math.degrees(hi)
    if "phi" in leg.setpoints:
        bound = max(bound, abs(math.degrees(leg.setpoints["phi"])) + 5.0)
    return bound


def _bank(run: _Run, i: int, idx) -> Verdict:
    bound = _bank_bound_deg(run, i)
    phi = np.abs(run.col("phi_deg", idx))
    t = run.col("t_s", idx)
    # a bank the leg began in is not its own, nor the roll the leg before began
    # (its bound holds for BANK_TRANSITION_S into this leg)
    before = _bank_bound_deg(run, i - 1) if i > 0 else bound
    first = t < t[0] + BANK_TRANSITION_S
    limit = np.where(first, max(bound, before, float(phi[0])), bound) + BANK_SLACK_DEG
    k = int(np.argmax(phi - limit))
    return _verdict("bank", i, float(phi[k] - limit[k]), 0.0,
                    f"|phi| up to {phi[k]:.1f} deg at {t[k] - t[0]:.1f} s into the leg "
                    f"(bound {limit[k] - BANK_SLACK_DEG:.1f} + {BANK_SLACK_DEG:g})")


def _top(env_lim, speed, h) -> np.ndarray:
    """The fastest true airspeed allowed at each altitude: the maximum operating speed
    (Vmo/Mmo, Vno) where the aircraft has one, else the envelope's top."""
    if speed is None:
        return np.full(len(h), float(env_lim.envelope["vt"][1]))
    return np.array([min(top_speed(speed.kcas, speed.mmo, float(z))[0],
                         float(env_lim.envelope["vt"][1])) for z in h])


def _speed(run: _Run, env_lim, idx_all) -> list:
    vt = run.col("vt_mps", idx_all)
    alpha = run.col("alpha_deg", idx_all)
    v_lo = STALL_MARGIN * env_lim.vs_mps
    speed = getattr(run.mission.limits, "speed", None) or getattr(env_lim, "speed", None)
    top = _top(env_lim, speed, run.col("h_m", idx_all))
    k = int(np.argmax(vt / top))
    what = speed.name if speed is not None else "the envelope's top"
    a_hi = math.degrees(env_lim.alpha_stall_rad)
    return [_verdict("speed", None, -float(np.min(vt)), -v_lo,
                     f"airspeed down to {np.min(vt):.1f} m/s (least {v_lo:.1f}: "
                     f"{STALL_MARGIN:g} x stall)"),
            _verdict("speed", None, float(vt[k] / top[k]), SPEED_TOP_SHARE,
                     f"airspeed up to {vt[k]:.1f} m/s, {100 * vt[k] / top[k]:.0f} % of "
                     f"{what} there ({top[k]:.1f} m/s)"),
            _verdict("speed", None, float(np.max(alpha)), a_hi,
                     f"alpha up to {np.max(alpha):.1f} deg (stall {a_hi:.1f})")]


def _setpoints(run: _Run, env: Envelope, i: int, idx) -> list:
    leg, rec = run.mission.legs[i], run.legs[i]
    if rec.get("ended_by") != "duration" or len(idx) < 2:
        return []
    start, end = idx[0], idx[-1]
    sp = leg.setpoints
    dh = float(sp["h"] - run.col("h_m", [start])[0]) if "h" in sp else 0.0
    dv = float(sp["vt"] - run.col("vt_mps", [start])[0]) if "vt" in sp else 0.0
    psi_sp = _psi_setpoint(run, i, leg, start)
    dpsi = float(wrap_180(psi_sp - run.col("psi_deg", [start])[0])) if psi_sp is not None \
        else 0.0
    need = setpoint_time_s(env, dh, dv, dpsi, run.vt_sp(i) or 1.0)
    if float(rec.get("duration_s", 0.0)) < need:
        return []
    errs = {}
    if "h" in sp:
        errs["h"] = abs(run.col("h_m", [end])[0] - sp["h"])
    if "vt" in sp:
        errs["vt"] = abs(run.col("vt_mps", [end])[0] - sp["vt"])
    if psi_sp is not None:
        errs["psi"] = abs(float(wrap_180(run.col("psi_deg", [end])[0] - psi_sp)))
    if "phi" in sp:
        errs["phi"] = abs(run.col("phi_deg", [end])[0] - math.degrees(sp["phi"]))
    worst = max(errs, key=lambda n: errs[n] / SETPOINT_TOL[n], default=None)
    if worst is None:
        return []
    ratio = float(errs[worst] / SETPOINT_TOL[worst])
    text = ", ".join(f"{n} {errs[n]:.2f}" for n in errs)
    return [_verdict("setpoints_reached", i, ratio, 1.0,
                     f"errors at the leg's end {text} (tolerances "
                     + ", ".join(f"{n} {SETPOINT_TOL[n]:g}" for n in errs) + ")")]


def _psi_setpoint(run: _Run, i: int, leg, start: int):
    """The heading set point the leg flew, deg (a relative one resolved), or None."""
    if leg.route is not None:
        return None
    if "psi" in leg.setpoints:
        return math.degrees(leg.setpoints["psi"])
    if leg.psi_relative_rad is not None:
        return float(run.col("psi_deg", [start])[0]) + math.degrees(leg.psi_relative_rad)
    return None


def _fallbacks(run: _Run) -> list:
    fb = np.nan_to_num(np.asarray(run.log.get("fallback", []), dtype=float)) > 0
    n = len(fb)
    longest, cur = 0, 0
    for f in fb:
        cur = cur + 1 if f else 0
        longest = max(longest, cur)
    share = float(np.count_nonzero(fb)) / n if n else math.nan
    return [_verdict("fallbacks", None, share, FALLBACK_SHARE,
                     f"{np.count_nonzero(fb)} of {n} steps fell back "
                     f"(limit {FALLBACK_SHARE:.0%})"),
            _verdict("fallbacks", None, longest, FALLBACK_RUN,
                     f"{longest} fallbacks in a row (limit {FALLBACK_RUN})")]


def judge_run(mission: Mission, run_dir, lim=None) -> list[Verdict]:
    """Every invariant that applies to a flown mission, judged.

    Parameters
    ----------
    mission : Mission
        What was flown (its legs, wind and settings).
    run_dir : path
        The run's directory (``flight.csv``, ``summary.json``).
    lim : autopilot.core.bounds.AircraftLimits, optional
        The aircraft's limits (default: ``mission.limits``).

    Returns
    -------
    list of Verdict
        One per invariant and leg it applies to; a leg the flight never reached is
        judged as not flown (``goto_reached`` / ``loiter_captured`` /
        ``setpoints_reached`` not ok).
    """
    run = _Run(mission, run_dir)
    lim = lim if lim is not None else mission.limits
    env = Envelope.of(lim)
    out = []
    for i, leg in enumerate(mission.legs):
        idx = run.rows(i)
        if len(idx) == 0 or i >= len(run.legs):
            kind = ("loiter_captured" if isinstance(leg.route, Loiter) else
                    "goto_reached" if leg.route is not None else "setpoints_reached")
            out.append(Verdict(kind, i, False, math.inf, 0.0, "leg never flown"))
            continue
        if isinstance(leg.route, Goto):
            out += _goto(run, i, idx)
        elif isinstance(leg.route, Loiter):
            out += _loiter(run, i, idx)
        else:
            out += _setpoints(run, env, i, idx)
        out.append(_bank(run, i, idx))
    out += _speed(run, lim, np.arange(len(run.log["t_s"])))
    out += _fallbacks(run)
    return out


def failures(verdicts) -> list[Verdict]:
    """The verdicts that are not ok."""
    return [v for v in verdicts if not v.ok]


__all__ = ["BANK_SLACK_DEG", "CAPTURE_TOL_M", "FALLBACK_RUN", "FALLBACK_SHARE",
           "INVARIANTS", "SETPOINT_TOL", "STALL_MARGIN", "Verdict", "failures", "judge_run"]
