"""Write an aircraft's standard missions into missions/aircraft/<name>/.

    python tools/aircraft_missions.py c172p c182 pa28 J3Cub t6texan2 737
    python tools/aircraft_missions.py path/to/my-aircraft --out missions/aircraft

Each is a climb, a heading change and a coordinated turn at the aircraft's own cruise
point, set points only (``autopilot.mission.standard``), from the limits derived from
its model (``autopilot check --aircraft NAME`` prints them).  Files that exist are
left alone unless ``--force``.  Prints a JSON line per file written.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def _scalar(v) -> str:
    if isinstance(v, float) and v.is_integer():
        return str(int(v))
    if isinstance(v, str):
        return json.dumps(v) if (not v or not v.replace("-", "").isalnum()) else v
    return str(v)


def _flow(d: dict) -> str:
    return "{" + ", ".join(f"{k}: {_scalar(v)}" for k, v in d.items()) + "}"


def mission_text(m: dict) -> str:
    """A mission mapping as a short YAML file (flow-style set points, like the shipped
    missions)."""
    lines = ["# Written by tools/aircraft_missions.py from the aircraft's derived limits",
             "# (docs/aircraft.md): set points only, the controller's defaults.",
             f"mission: {m['mission']}",
             f"description: {json.dumps(m['description'])}",
             f"aircraft: {_scalar(str(m['aircraft']))}"]
    if m.get("configuration"):
        lines.append(f"configuration: {_flow(m['configuration'])}")
    lines += [f"initial: {_flow(m['initial'])}", "legs:"]
    for leg in m["legs"]:
        lines += [f"  - name: {leg['name']}", f"    setpoints: {_flow(leg['setpoints'])}",
                  f"    end: {_flow(leg['end'])}"]
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("aircraft", nargs="+", help="wheel model names or aircraft folders")
    p.add_argument("--out", default="missions/aircraft", help="root folder")
    p.add_argument("--force", action="store_true", help="overwrite existing files")
    a = p.parse_args(argv)
    from autopilot.core.errors import AutopilotError
    from autopilot.mission import parse_mission
    from autopilot.mission.standard import standard_missions

    for ac in a.aircraft:
        try:
            missions = standard_missions(ac)
        except AutopilotError as exc:
            print(f"aircraft_missions: {exc}", file=sys.stderr)
            return 2
        for kind, m in missions.items():
            name = m["mission"].rsplit("-", 1)[0]
            path = Path(a.out) / name / f"{kind}.yaml"
            if path.exists() and not a.force:
                continue
            parse_mission(m, str(path))          # what is written must load
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(mission_text(m))
            print(json.dumps({"wrote": str(path), "aircraft": name, "kind": kind}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
