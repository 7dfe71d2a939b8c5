"""Fly a mission from Python and read its summary.

The mission is built in code as the same mapping a mission file holds (format:
docs/missions.md), validated by the loader ``autopilot fly`` uses, flown headless
with JSBSim's c172p and INL-MPC, and its ``summary.json`` read back.

    python examples/fly_mission.py [OUT_DIR]      # about 2 s

With OUT_DIR the log and the summary stay there; without it they go to a temporary
directory that is removed when the script ends (nothing is left behind).
"""

import json
import sys
import tempfile
from pathlib import Path

from autopilot.flight import fly
from autopilot.mission import parse_mission

# A heading change of 45 deg to the right at 1000 m and 45 m/s, with the paper's
# heading-change weights (docs/design.md); it ends once settled, after 60 s at most.
MISSION = {
    "mission": "example-heading",
    "initial": {"h_m": 1000, "vt_mps": 45, "psi_deg": 0},
    "legs": [{
        "name": "turn-right-45",
        "setpoints": {"vt_mps": 45, "beta_deg": 0, "psi_deg": "+45", "h_m": 1000},
        "q": {"vt_mps": 10, "beta_deg": 1, "psi_deg": 1, "h_m": 10},
        "end": {"settled": {"tolerances": {"psi_deg": 1, "h_m": 5}, "for_s": 5},
                "max_s": 60},
    }],
}


def main(out_dir: Path, keep: bool = True) -> int:
    mission = parse_mission(MISSION, "examples/fly_mission.py")  # raises AutopilotError
    result = fly(mission, out_dir, plots=False)
    summary = json.loads((out_dir / "summary.json").read_text())  # == result.summary
    leg = summary["legs"][0]
    psi, h = leg["states"]["psi_deg"], leg["states"]["h_m"]
    print(f"{summary['mission']}: {result.status}, {summary['steps']} steps, "
          f"{summary['real_time_factor']:.0f}x real time")
    print(f"leg {leg['name']}: ended by {leg['ended_by']} after {leg['duration_s']:.1f} s; "
          f"settled at {leg['settled_at_s']:.1f} s")
    print(f"heading overshoot {psi['overshoot']:.2f} deg, max |h - 1000| "
          f"{h['max_abs_dev']:.2f} m, fallbacks {leg['fallbacks']}")
    print(f"log and summary in {out_dir}/" if keep else
          "log and summary removed with their temporary directory (give OUT_DIR to keep them)")
    return result.exit_code


if __name__ == "__main__":
    if len(sys.argv) > 1:
        sys.exit(main(Path(sys.argv[1])))
    with tempfile.TemporaryDirectory(prefix="fly-") as tmp:
        code = main(Path(tmp) / "run", keep=False)
    sys.exit(code)
