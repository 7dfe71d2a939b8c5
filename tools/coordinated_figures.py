"""The figures of coordinated flight by default, measured on the shipped missions.

Two measurements, both from the true state in ``flight.csv``:

* ``missions/first-mission.yaml`` (set points only, no ``beta_deg``) flown as it is and
  with ``beta_deg: 0`` added to every leg: :func:`autopilot.analysis.criteria.judge`'s verdict on
  both, the largest |beta|, and the median controller step of each (floor: within
  1.2x of the ``beta_deg: 0`` flight);
* every calm-air, fault-free shipped mission (``missions/*.yaml`` and
  ``missions/envelope/*.yaml``: no turbulence, no faults) flown with its ``beta_deg``
  set points removed: the largest |beta| (floor: at most 1 deg).

    python tools/coordinated_figures.py --out runs/coordinated.json [--missions a,b]

Prints a markdown table; writes every flight's figures as JSON.  A few minutes of
wall time on this project's 2-core machine.
"""

from __future__ import annotations

import argparse
import copy
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from autopilot.analysis.criteria import judge
from autopilot.core.yamldoc import read_yaml
from autopilot.flight import fly
from autopilot.mission import parse_mission
from autopilot.record.log import read_log

REPO = Path(__file__).resolve().parents[1]
MISSIONS = REPO / "missions"


def without_beta(doc: dict) -> dict:
    """The mission document with every leg's ``beta_deg`` set point removed."""
    out = copy.deepcopy(doc)
    for leg in out.get("legs", []):
        sp = leg.get("setpoints")
        if isinstance(sp, dict):
            sp.pop("beta_deg", None)
        q = leg.get("q")
        if isinstance(q, dict):
            q.pop("beta_deg", None)
    return out


def with_beta_zero(doc: dict) -> dict:
    """The mission document with ``beta_deg: 0`` in every leg's set points."""
    out = copy.deepcopy(doc)
    for leg in out.get("legs", []):
        leg.setdefault("setpoints", {})["beta_deg"] = 0
    return out


def calm_and_fault_free(doc: dict) -> bool:
    """No turbulence anywhere and no faults: the missions the |beta| floor
    is measured on."""
    turb = (doc.get("initial") or {}).get("turbulence")
    return not doc.get("faults") and not turb


def fly_doc(doc: dict, shown: str, work: Path) -> dict:
    """Fly one mission document; its figures."""
    mission = parse_mission(doc, shown)
    out = work / f"{mission.name}-{time.monotonic_ns()}"
    result = fly(mission, out, plots=False)
    log = read_log(out / "flight.csv")
    verdict = judge(mission, log)
    step = np.asarray(log["ctrl_ms"], dtype=float)[1:]
    return {"status": result.status, "max_abs_beta_deg": float(np.nanmax(np.abs(
        log["beta_deg"]))), "median_step_ms": float(np.nanmedian(step)),
        "envelope_ok": bool(verdict.ok),
        "envelope_failures": [str(c) for c in verdict.failures()]}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="the JSON file to write")
    ap.add_argument("--missions", default=None,
                    help="comma-separated mission paths under missions/ (default: all)")
    args = ap.parse_args(argv)
    if args.missions:
        paths = [MISSIONS / f"{m}.yaml" for m in args.missions.split(",")]
    else:
        paths = sorted(MISSIONS.glob("*.yaml")) + sorted((MISSIONS / "envelope").glob("*.yaml"))
    report = {"first_mission": {}, "missions": {}}
    with tempfile.TemporaryDirectory(prefix="coordinated-") as tmp:
        work = Path(tmp)
        first = read_yaml(MISSIONS / "first-mission.yaml", "first-mission.yaml")
        report["first_mission"]["as_written"] = fly_doc(first, "first-mission", work)
        report["first_mission"]["beta_deg_0"] = fly_doc(with_beta_zero(first),
                                                        "first-mission", work)
        for p in paths:
            doc = read_yaml(p, str(p))
            if not calm_and_fault_free(doc) or p.name == "soak.yaml":
                continue
            name = str(p.relative_to(MISSIONS))
            report["missions"][name] = fly_doc(without_beta(doc), name, work)
            print(f"  {name}: |beta| {report['missions'][name]['max_abs_beta_deg']:.3f} "
                  "deg", file=sys.stderr, flush=True)
    a, b = report["first_mission"]["as_written"], report["first_mission"]["beta_deg_0"]
    ratio = a["median_step_ms"] / b["median_step_ms"]
    report["first_mission"]["step_ratio"] = ratio
    Path(args.out).write_text(json.dumps(report, indent=2) + "\n", encoding="utf-8")
    print("| first-mission | envelope floors | max \\|beta\\| | median step |")
    print("|---|---|---|---|")
    for key, f in (("as written (no beta_deg)", a), ("beta_deg: 0 on every leg", b)):
        ok = "pass" if f["envelope_ok"] else "FAIL: " + "; ".join(f["envelope_failures"])
        print(f"| {key} | {ok} | {f['max_abs_beta_deg']:.3f} deg | "
              f"{f['median_step_ms']:.2f} ms |")
    print(f"\nstep ratio {ratio:.2f} (floor 1.2)\n")
    print("| mission, beta_deg removed | max \\|beta\\| (floor 1 deg) | complete |")
    print("|---|---|---|")
    for name, f in report["missions"].items():
        print(f"| `{name}` | {f['max_abs_beta_deg']:.3f} deg | {f['status']} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
