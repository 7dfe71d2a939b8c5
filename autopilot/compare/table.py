"""The table ``autopilot compare`` prints, from a comparison's summary alone."""

from __future__ import annotations

from autopilot.compare.names import (
    ACCEL_KEYS,
    MEDIAN_LIMIT,
    MODE_REL_LIMIT,
    NAMED_MODES,
    P95_LIMIT,
    RESPONSE_INPUTS,
    RESPONSE_STATES,
    STATE_KEYS,
)
from autopilot.mission import STATE_KEY_OF


def _fmt_mode(z) -> str:
    if z is None:
        return "-"
    re_, im = z
    return f"{re_:.3f}" if abs(im) < 1e-9 else f"{re_:.3f}{im:+.3f}j"


def format_table(summary: dict) -> str:
    """The printed table of a comparison summary (the trim and all five parts)."""
    lines = _trim_lines(summary)
    der = summary["derivatives"]
    lines.append("1. derivative mismatch |model - JSBSim| (median / p95 / max; guard "
                 "median / p95)")
    lines.append(f"   {'component':<13}{'envelope n=' + str(der['envelope']['n']):>28}"
                 f"{'log n=' + str(der['log']['n']):>28}{'guard':>14}")
    for k in ACCEL_KEYS:
        e, g = der["envelope"]["accelerations"][k], der["log"]["accelerations"][k]
        lines.append(f"   {k:<13}{e['median']:>9.4f}{e['p95']:>9.4f}{e['max']:>10.4f}"
                     f"{g['median']:>9.4f}{g['p95']:>9.4f}{g['max']:>10.4f}"
                     f"{MEDIAN_LIMIT[k]:>7g}/{P95_LIMIT[k]:g}")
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
        lines.append("   " + f"{k:<11}" + "".join(f"{pred['rms'][k][i]:>11.3f}" for i in idx)
                     + f"{pred['max'][k][-1]:>11.3f}{pred['plant_vs_log']['rms'][k][-1]:>11.3f}"
                     + f"{pred['at_horizon'][k]['rms_over_typ']:>9.2f}")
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
    lines.append("guards (issues 6 and 21): " + ("all pass" if summary["guards_ok"]
                                                  else "FAIL"))
    return "\n".join(lines)


def _trim_lines(summary: dict) -> list[str]:
    """The aircraft and part 0: model and JSBSim trims at the cruise point."""
    cr = summary.get("cruise", {})
    lines = [f"aircraft {summary.get('aircraft', 'c172p')}, cruise point "
             f"{cr.get('h_m', 1000):g} m, {cr.get('vt_mps', 45):g} m/s"]
    trim = summary.get("trim")
    if trim is None:          # a summary written before issue 21
        return lines + [""]
    lines.append("0. trim: model vs JSBSim (guard |diff|)")
    for k, g in trim["guards"].items():
        lines.append(f"   {k:<10}{trim['model'][k]:>10.3f}{trim['jsbsim'][k]:>10.3f}"
                     f"{trim['diff'][k]:>+10.3f}   <= {g['limit']:g}  "
                     f"{'ok' if g['ok'] else 'NO'}")
    return lines + [""]


def _pct(v) -> str:
    return "-" if v is None else f"{100 * v:.1f}%"


def _mode_lines(modes: list) -> list[str]:
    """Part 4's rows: each mode's frequency (|z|) and damping (Re z) error, the guard."""
    lines = ["4. modes: model vs JSBSim FGLinearization (8 states: Vt, alpha, theta, q, "
             "beta, phi, p, r)",
             "   freq = |z|, damp = Re z, errors against JSBSim's; the guard (ok) is on freq "
             "and stability",
             f"   {'vt':>4} {'mode':<13}{'model':>18}{'JSBSim':>18}{'freq err':>10}"
             f"{'damp err':>10}  ok"]
    off = []
    for m in modes:
        for name in NAMED_MODES:
            row = m[name]
            if name == "spiral":
                err = row.get("abs_err_per_s")
                freq, damp = "-", "-" if err is None else f"{err:.4f}/s"
            else:
                freq, damp = _pct(row.get("rel_err_magnitude")), _pct(
                    row.get("rel_err_damping"))
                if row.get("damping_within_limit") is False:
                    off.append(f"{name} at {m['vt_mps']:g} m/s ({damp})")
            lines.append(f"   {m['vt_mps']:>4g} {name:<13}{_fmt_mode(row['model']):>18}"
                         f"{_fmt_mode(row['jsbsim']):>18}{freq:>10}{damp:>10}  "
                         f"{'yes' if row['ok'] else 'NO'}")
    if off:
        lines.append(f"   damping off by {100 * MODE_REL_LIMIT:g} % or more (outside the "
                     f"guard): {', '.join(off)}")
    return lines
