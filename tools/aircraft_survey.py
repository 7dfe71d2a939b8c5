"""Translate every aircraft of the jsbsim wheel and report what was derived or refused.

Usage, from the repository root with the package installed (``pip install -e .``)::

    python tools/aircraft_survey.py                  # every wheel model; runs/aircraft_survey.json
    python tools/aircraft_survey.py c172p 737 --markdown

For each aircraft: whether ``autopilot.aircraft.load`` accepts it, and if not the one
line it refuses it with; for those it accepts, the metrics, the default loading
(mass, CG, inertia in the Stevens-Lewis sign), the physical control ranges and
command gains from the FCS, the rate bounds, the inputs, commands and propulsion
outputs the aerodynamics reads, and how many definitions the model has.  Over the
whole wheel it counts the operators and the FCS components the aerodynamics and
its flight-control systems use.  ``--markdown`` prints the tables docs/aircraft.md
shows.  Writes ``aircraft_survey.json``.
"""

from __future__ import annotations

import argparse
import collections
import json
import sys
from pathlib import Path

from autopilot.aircraft import load, wheel_aircraft
from autopilot.aircraft.aero.ops import OPS
from autopilot.aircraft.definition import read_definition
from autopilot.aircraft.fcs.system import DYNAMIC, STATIC
from autopilot.aircraft.locate import locate
from autopilot.core.errors import AutopilotError

_DATA = {"property", "p", "value", "v", "description", "independentVar", "tableData"}


def derived(ac) -> dict:
    """What the translator derived for one aircraft (SI, S-L signs)."""
    met, mass = ac.metrics, ac.mass
    lo, hi = ac.u_range()
    return {
        "S_m2": met.S_m2, "b_m": met.b_m, "cbar_m": met.cbar_m,
        "aero_rp_in": list(met.aero_rp_in), "mass_kg": mass.mass_kg,
        "cg_in": list(mass.cg_in), "inertia_kgm2": mass.inertia_kgm2(),
        "u_min": lo.tolist(), "u_max": hi.tolist(),
        "gains_deg_per_cmd": {ac.controls[ch].command: list(ac.controls[ch].gains())
                              for ch in (1, 2, 3)},
        "surfaces": [ac.controls[ch].surface for ch in (1, 2, 3)],
        "rate_limits": ac.rate_limits(),
        "force_frame": ac.aero.force_frame,
        "inputs": list(ac.aero.inputs), "propulsion": list(ac.aero.propulsion),
        "definitions": len(ac.aero.defs), "values": len(ac.aero.values),
        "gear_down": ac.frozen["gear/gear-pos-norm"] == 1.0,
    }


def vocabulary(names) -> dict:
    """Operator and FCS component counts over the aircraft's definitions."""
    ops, comps = collections.Counter(), collections.Counter()
    for name in names:
        try:
            d = read_definition(locate(name))
        except AutopilotError:
            continue
        if d.aerodynamics is not None:
            for f in d.aerodynamics.iter("function"):
                for n in _descendants(f):
                    if n.tag in OPS or n.tag in ("table", "t", "pi"):
                        ops["table" if n.tag == "t" else n.tag] += 1
        for sec in d.systems:
            for ch in sec.findall("channel"):
                for comp in ch.children:
                    if comp.tag in STATIC or comp.tag in DYNAMIC:
                        comps[comp.tag] += 1
    return {"aero_operators": dict(ops.most_common()),
            "fcs_components": dict(comps.most_common())}


def _descendants(node):
    for c in node.children:
        if c.tag not in _DATA:
            yield c
        yield from _descendants(c)


def markdown(results: dict) -> str:
    """The derived figures as Markdown tables."""
    rows = ["| aircraft | S m^2 | b m | cbar m | mass kg | Jx | Jy | Jz | Jxz kg m^2 |",
            "|---|---|---|---|---|---|---|---|---|"]
    ranges = ["| aircraft | de deg | da deg | dr deg | gear | inputs read |",
              "|---|---|---|---|---|---|"]
    for name, r in results.items():
        if "refused" in r:
            continue
        J = r["inertia_kgm2"]
        rows.append(f"| {name} | {r['S_m2']:.3f} | {r['b_m']:.3f} | {r['cbar_m']:.3f} | "
                    f"{r['mass_kg']:.1f} | {J['Jx']:.1f} | {J['Jy']:.1f} | {J['Jz']:.1f} | "
                    f"{J['Jxz']:.1f} |")
        lo, hi = r["u_min"], r["u_max"]
        ranges.append(f"| {name} | {lo[1]:.4f} .. {hi[1]:.4f} | {lo[2]:.4f} .. {hi[2]:.4f} "
                      f"| {lo[3]:.4f} .. {hi[3]:.4f} | {'down' if r['gear_down'] else 'up'} "
                      f"| {len(r['inputs'])} |")
    refused = ["| aircraft | refused with |", "|---|---|"]
    for name, r in results.items():
        if "refused" in r:
            refused.append(f"| {name} | {r['refused'].split(': ', 1)[-1]} |")
    return "\n".join(rows + [""] + ranges + [""] + refused)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("aircraft", nargs="*", help="wheel names (default: all)")
    ap.add_argument("--markdown", action="store_true", help="print Markdown tables")
    ap.add_argument("--out", type=Path, default=Path("runs"))
    args = ap.parse_args(argv)
    names = args.aircraft or wheel_aircraft()
    results = {}
    for name in names:
        try:
            results[name] = derived(load(name))
        except AutopilotError as exc:
            results[name] = {"refused": str(exc)}
    out = {"aircraft": results, "vocabulary": vocabulary(names)}
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "aircraft_survey.json"
    path.write_text(json.dumps(out, indent=2) + "\n")
    ok = [n for n, r in results.items() if "refused" not in r]
    print(f"translated {len(ok)} of {len(names)}: {', '.join(ok)}")
    if args.markdown:
        print(markdown(results))
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
