"""The table ``autopilot compare`` prints, from a comparison's summary alone."""

from __future__ import annotations

import math

from autopilot.apps.compare.guards import failing, guards_pass
from autopilot.apps.compare.names import (
    ACCEL_KEYS,
    MEDIAN_LIMIT,
    MODE_REL_LIMIT,
    NAMED_MODES,
    OSCILLATORY_MODES,
    P95_LIMIT,
    PARTS,
    RESPONSE_INPUTS,
    RESPONSE_STATES,
    SPIRAL_ABS_LIMIT_PER_S,
    STATE_KEYS,
)
from autopilot.mission import STATE_KEY_OF


def _cell(v: float, width: int = 11, fmt: str = ".3f") -> str:
    """A figure in its column; one that diverged (1e6 or more) in powers of ten, one
    missing (a summary read back: JSON has no NaN) as "-"."""
    if v is None:
        return f"{'-':>{width}}"
    return f"{v:>{width}.3g}" if abs(v) >= 1e6 else f"{v:>{width}{fmt}}"


def _verdict(ok) -> str:
    return "ok" if ok is True else "FAIL"


def format_table(summary: dict) -> str:
    """The printed table of a comparison summary: parts 0 to 5 in order, each guard's
    verdict beside its figure, and the verdict of all of them."""
    verdicts = {g["name"]: g["ok"] for g in summary.get("guards", [])}
    lines = _trim_lines(summary)
    der = summary["derivatives"]
    lines.append("1. derivative mismatch |model - JSBSim| (median / p95 / max; guard "
                 "median / p95, both sets)")
    lines.append(f"   {'component':<13}{'envelope n=' + str(der['envelope']['n']):>28}"
                 f"{'log n=' + str(der['log']['n']):>28}{'guard':>14}")
    for k in ACCEL_KEYS:
        e, g = der["envelope"]["accelerations"][k], der["log"]["accelerations"][k]
        bad = [f"{w} {st}" for w in ("envelope", "log") for st in ("median", "p95")
               if verdicts.get(f"{w} {k} {st}") is not True]
        lines.append(f"   {k:<13}{e['median']:>9.4f}{e['p95']:>9.4f}{e['max']:>10.4f}"
                     f"{g['median']:>9.4f}{g['p95']:>9.4f}{g['max']:>10.4f}"
                     f"{MEDIAN_LIMIT[k]:>7g}/{P95_LIMIT[k]:g}  "
                     + ("ok" if not bad else "FAIL (" + ", ".join(bad) + ")"))
    pred = summary["prediction"]
    look = pred["lookahead_s"]
    cols = [k for k in (2, 5, 10) if any(abs(t - k) < 1e-6 for t in look)]
    idx = [min(range(len(look)), key=lambda i, c=c: abs(look[i] - c)) for c in cols]
    lines.append("")
    lines.append(f"2. prediction mismatch over the horizon, {pred['n_starts']} starts "
                 "(RMS at look-ahead; max and JSBSim-vs-log RMS at "
                 f"{look[-1]:g} s)")
    lines.append("   " + f"{'state':<11}" + "".join(f"{'rms ' + f'{c:g}' + ' s':>11}"
                                                      for c in cols)
                 + f"{'max':>11}{'vs log':>11}{'rms/typ':>9}")
    for k in STATE_KEYS:
        lines.append("   " + f"{k:<11}" + "".join(_cell(pred['rms'][k][i]) for i in idx)
                     + _cell(pred['max'][k][-1]) + _cell(pred['plant_vs_log']['rms'][k][-1])
                     + _cell(pred['at_horizon'][k]['rms_over_typ'], 9, ".2f"))
    w = pred["worst_at_horizon"]
    lines.append(f"   worst at {look[-1]:g} s (relative to x_typ): {w['state']} RMS "
                 f"{w['rms']:.3f}, max {w['max']:.3f} ({w['rms_over_typ']:.2f} x typical)")
    lines.append("")
    lines.append("3. step / doublet responses from trim: RMS(model - JSBSim) of the "
                 "deviation from trim")
    for name, _, _ in RESPONSE_INPUTS:
        r = summary["responses"][name]
        parts = []
        for kind in ("step", "doublet"):
            parts.append(kind + " " + ", ".join(
                f"{s} {r[kind]['rms_diff'][STATE_KEY_OF[s]]:.3f}" for s in RESPONSE_STATES[name]))
        lines.append(f"   {name:<5}" + "; ".join(parts))
    lines.append("")
    lines += _mode_lines(summary["modes"])
    lines.append("")
    simp = summary["simplifications"]
    lines.append("5. simplifications: score with the effect off (full model first; cost = "
                 "increase)")
    parts = ("derivatives", "derivatives_log", "prediction", "modes")
    lines.append(f"   {'option off':<17}" + "".join(f"{p:>20}" for p in parts))
    lines.append(f"   {'(full model)':<17}" + "".join(f"{simp['base_score'][p]:>10.3f}{'':10}"
                                                     for p in parts))
    for name, s in simp["options"].items():
        lines.append(f"   {name:<17}" + "".join(
            f"{s['score'][p]:>10.3f} ({s['cost'][p]:+7.2f})" for p in parts))
    lines.append("   costliest: " + ", ".join(f"{p} {n}" for p, n in simp["costliest"].items()))
    lines.append("")
    lines.append(guards_line(summary.get("guards", [])))
    return "\n".join(lines)


def guards_line(guards: list) -> str:
    """The last line: "all N pass" only when every guard line passes, else which fail."""
    if guards_pass(guards):
        return f"guards: all {len(guards)} pass"
    bad = failing(guards)
    return (f"guards: FAIL, {len(bad)} of {len(guards)}: "
            + ", ".join(bad[:8]) + (", ..." if len(bad) > 8 else ""))


def format_times(summary: dict, startup_s: float | None = None) -> str:
    """Where the run's time went, part by part, as the command prints it last.

    Parameters
    ----------
    summary : dict
        With ``timings_s`` (wall and CPU seconds per step), ``wall_s`` and ``cpu_s``.
    startup_s : float, optional
        The process's time before the comparison started (interpreter and imports).

    Returns
    -------
    str
        "time (wall / cpu s): startup 1.0, setup 1.3 / 1.1, part 0 trim 0.4 / 0.4,
        flight 8.0 / 6.1, ... other 0.2; total 36 s" on one line.
    """
    t = summary.get("timings_s", {})
    keys = [("setup", "setup"), (f"part 0 {PARTS[0]}", PARTS[0]), ("flight", "fly")]
    keys += [(f"part {i} {p}", p) for i, p in enumerate(PARTS) if i]
    keys.append(("plots", "plots"))
    items = [] if startup_s is None else [f"startup {startup_s:.1f}"]
    known = 0.0
    for label, key in keys:
        if f"{key}_s" in t:
            known += t[f"{key}_s"]
            cpu = t.get(f"{key}_cpu_s")
            items.append(f"{label} {t[f'{key}_s']:.1f}"
                         + ("" if cpu is None else f" / {cpu:.1f}"))
    items.append(f"other {summary['wall_s'] - known:.1f}")
    total = summary["wall_s"] + (startup_s or 0.0)
    cpu = summary.get("cpu_s")
    return ("time (wall / cpu, s): " + ", ".join(items) + f"; total {total:.1f} s"
            + ("" if cpu is None else f" (compare's cpu {cpu:.1f} s)"))


def _trim_lines(summary: dict) -> list[str]:
    """The aircraft and part 0: model and JSBSim trims at the cruise point."""
    cr = summary.get("cruise", {})
    lines = [f"aircraft {summary.get('aircraft', 'c172p')}, trim point "
             f"{cr.get('h_m', 1000):g} m, {cr.get('vt_mps', 45):g} m/s"]
    trim = summary.get("trim")
    if trim is None:          # a summary written before trims were compared
        return lines + [""]
    src = summary.get("trim_point", {}).get("source", "derived cruise")
    lines[0] += f" ({src})"
    lines.append("0. trim: model vs JSBSim (model, JSBSim, diff; guard |diff|)")
    for k, g in trim["guards"].items():
        lines.append(f"   {k:<10}{trim['model'][k]:>10.3f}{trim['jsbsim'][k]:>10.3f}"
                     f"{trim['diff'][k]:>+10.3f}   <= {g['limit']:g}  {_verdict(g['ok'])}")
    return lines + [""]


def _num(v, fmt: str, unit: str = "") -> str:
    """A figure, or "-" when it is missing or not a number."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    return f"{v:{fmt}}{unit}"


def _mode_line(vt, name: str, row: dict) -> str:
    """One named mode: each figure model / JSBSim, its error and its guard's verdict
    right after it; the damping ratio's error without one (it is not a guard)."""
    mo, mj = row.get("figures", {}).get("model", {}), row.get("figures", {}).get("jsbsim", {})
    gd = row.get("guards", {})

    def cell(label, key, fmt, unit, err, err_fmt, err_unit="", width=25):
        return (f"{label} {_num(mo.get(key), fmt)} / {_num(mj.get(key), fmt)} {unit}"
                .ljust(width) + f"{_num(err, err_fmt, err_unit):>8}")
    if name in OSCILLATORY_MODES:
        first = cell("wn", "omega_n_radps", ".3f", "rad/s",
                     _pc(row.get("omega_n_rel_err")), "+.1f", " %")
        first += f" {_verdict(gd['omega_n']['ok']):<5}"
        second = cell("zeta", "zeta", ".3f", "", row.get("zeta_err"), "+.3f", width=18)
    elif name == "roll":
        first = cell("tau", "tau_s", ".3f", "s", _pc(row.get("tau_rel_err")), "+.1f", " %")
        first += f" {_verdict(gd['tau']['ok']):<5}"
        second = " " * 26
    else:
        mo = {"re": None if row.get("model") is None else row["model"][0], **mo}
        mj = {"re": None if row.get("jsbsim") is None else row["jsbsim"][0], **mj}
        first = cell("Re", "re", "+.4f", "1/s", row.get("sigma_err_per_s"), "+.4f")
        first += f" {_verdict(gd['sigma']['ok']):<5}"
        return (f"   {vt:>4g} {name:<13}{first}  (tau {_num(mo.get('tau_s'), '.0f')} / "
                f"{_num(mj.get('tau_s'), '.0f')} s)")
    return (f"   {vt:>4g} {name:<13}{first}  {second}  stability "
            f"{_verdict(gd['stability']['ok'])}")


def _pc(v):
    return None if v is None else 100.0 * v


def _mode_lines(modes: list) -> list[str]:
    """Part 4's rows: each mode by natural frequency and damping ratio (a real mode by
    its time constant), model / JSBSim, every guard's verdict beside its figure."""
    lines = ["4. modes: model / JSBSim FGLinearization (8 states: Vt, alpha, theta, q, "
             "beta, phi, p, r)",
             "   a pair sigma +- j wd by wn = |lambda| (rad/s) and zeta = -sigma / wn, a "
             "real mode by tau = -1 / sigma",
             f"   (s; < 0: divergent). Guards: wn and the roll's tau within "
             f"{100 * MODE_REL_LIMIT:g} %, the stability",
             f"   (sign of zeta, tau) JSBSim's, the spiral's sigma within "
             f"{SPIRAL_ABS_LIMIT_PER_S:g} 1/s; zeta's error: not a guard"]
    worst = None
    for m in modes:
        if m.get("error"):
            lines.append(f"   {m['vt_mps']:>4g} no trim: {m['error']} (its guards fail)")
        for name in NAMED_MODES:
            row = m[name]
            lines.append(_mode_line(m["vt_mps"], name, row))
            dz = row.get("zeta_err")
            if dz is not None and math.isfinite(dz) and (worst is None or
                                                         abs(dz) > abs(worst[0])):
                worst = (dz, name, m["vt_mps"], row["figures"])
    if worst is not None:
        dz, name, vt, fig = worst
        lines.append(f"   largest zeta difference: {name} at {vt:g} m/s, "
                     f"{fig['model']['zeta']:.3f} against JSBSim's "
                     f"{fig['jsbsim']['zeta']:.3f} ({dz:+.3f}; not a guard)")
    return lines
