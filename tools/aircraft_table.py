"""What was derived for each aircraft, and its trim against JSBSim's (docs/aircraft.md).

    python tools/aircraft_table.py c172p c182 pa28 J3Cub t6texan2 737 [--json]

Prints two markdown tables: the derived limits (``autopilot.model.envelope``: cruise,
stall, largest level speed, climb, ceiling, glide, envelope, typical deviation, engine
lag), and the model's straight-and-level trim at the cruise point against JSBSim's own
(``autopilot compare``'s part 0) with the trim guards (throttle 0.03, elevator
0.5 deg, alpha 0.3 deg).  ``--json`` prints one JSON line per aircraft instead.
"""

from __future__ import annotations

import argparse
import json
import math
import tempfile


def row(aircraft) -> dict:
    """The derived limits and the trim comparison of one aircraft."""
    from autopilot.apps.compare.scenario import Scenario, trim_comparison

    sc = Scenario.of(aircraft)
    lim = sc.limits
    with tempfile.TemporaryDirectory() as tmp:
        trim = trim_comparison(sc.model(), sc.plant(tmp), sc.trim_h_m, sc.cruise_vt_mps)
    return {"aircraft": lim.aircraft, "cruise": list(lim.cruise), "vs_mps": lim.vs_mps,
            "alpha_stall_deg": math.degrees(lim.alpha_stall_rad), "cl_max": lim.cl_max,
            "vt_level_max_mps": lim.vt_level_max_mps, "climb_mps": lim.climb_mps,
            "ceiling_m": lim.ceiling_m, "best_glide": list(lim.best_glide),
            "envelope_vt": list(lim.envelope["vt"]), "envelope_h": list(lim.envelope["h"]),
            "x_typ_vt_mps": lim.x_typ_vt_mps, "engine_tau_s": lim.engine_tau_s,
            "trim": trim}


def tables(rows) -> str:
    """The two markdown tables."""
    out = ["| aircraft | cruise m / m/s | stall m/s (alpha, CL) | level to m/s | climb m/s | "
           "ceiling m | best glide m/s, L/D | set points vt m/s, h m | typical vt | lag s |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out.append(
            f"| {r['aircraft']} | {r['cruise'][0]:g} / {r['cruise'][1]:g} | "
            f"{r['vs_mps']:.1f} ({r['alpha_stall_deg']:.1f}°, {r['cl_max']:.2f}) | "
            f"{r['vt_level_max_mps']:.1f} | {r['climb_mps']:.2f} | {r['ceiling_m']:.0f} | "
            f"{r['best_glide'][0]:g}, {r['best_glide'][1]:g} | "
            f"{r['envelope_vt'][0]:g}–{r['envelope_vt'][1]:g}, "
            f"{r['envelope_h'][0]:g}–{r['envelope_h'][1]:g} | {r['x_typ_vt_mps']:g} | "
            f"{r['engine_tau_s']:g} |")
    out += ["", "| aircraft | throttle model / JSBSim | elevator deg | alpha deg | guards |",
            "|---|---|---|---|---|"]
    for r in rows:
        t = r["trim"]
        cells = [f"{t['model'][k]:.3f} / {t['jsbsim'][k]:.3f} ({t['diff'][k]:+.3f})"
                 for k in ("thtl", "de_deg", "alpha_deg")]
        out.append(f"| {r['aircraft']} | " + " | ".join(cells)
                   + f" | {'pass' if t['ok'] else 'FAIL'} |")
    return "\n".join(out)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("aircraft", nargs="+")
    p.add_argument("--json", action="store_true")
    a = p.parse_args(argv)
    rows = [row(ac) for ac in a.aircraft]
    if a.json:
        for r in rows:
            print(json.dumps(r))
    else:
        print(tables(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
