"""The estimation floors, measured open loop on real flights.

Usage, from the repository root with the package installed (``pip install -e .``)::

    python tools/estimator_figures.py                  # every case, estimator_figures.json
    python tools/estimator_figures.py --case gps-lost  # one case
    python tools/estimator_figures.py --seeds 5        # each case over seeds 0..4

Each case flies a shipped mission with ``autopilot.flight.fly`` and today's
controller on the true state, with realistic sensors and the EKF run alongside on
the truth (:class:`autopilot.estimation.shadow.ShadowPlant`), and compares the
estimate with the truth every control period:

* ``calm-*``: estimation error RMS and max of vt, alpha, beta, phi, theta, psi, h
  (floors: 0.2 m/s, 0.3 deg for alpha, beta, phi, theta, 1 deg psi, 0.5 m h);
* ``wind-8``: missions/heading.yaml in an 8 m/s wind from 045; the largest
  horizontal wind error from 60 s on (floor 0.5 m/s);
* ``gps-lost``: missions/heading.yaml in a 5 m/s wind, GPS lost 20..80 s (through
  the turn); the horizontal position error when the GPS comes back (floor 30 m);
* ``pitot-frozen``: missions/envelope/speed-up.yaml, the pitot frozen at 10 s; when
  the estimator flags it (floor 5 s) and the airspeed error afterwards;
* ``loaded-150`` (missions/heading.yaml with 150 kg of payload and the CG 8 cm
  forward, which the model does not know), ``gusty`` (missions/envelope/
  gusty-changes.yaml, severity-3 turbulence): no floor, reported.

Writes ``estimator_figures.json`` (``--out``, default the current directory) and
prints one line per case.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from autopilot.core.states import STATE_NAMES
from autopilot.estimation import Estimator
from autopilot.estimation.shadow import ShadowPlant
from autopilot.flight import fly, make_plant
from autopilot.mission import PlantLoading, load_mission
from autopilot.sensors import SensorFault, SensorSuite

MISSIONS = Path(__file__).resolve().parents[1] / "missions"
#: the states with a floor, and the floor (m/s, deg, m): docs/sensors.md
FLOORS = {"vt": 0.2, "alpha": 0.3, "beta": 0.3, "phi": 0.3, "theta": 0.3, "psi": 1.0,
          "h": 0.5}
WIND_8 = (-8.0 / math.sqrt(2.0), -8.0 / math.sqrt(2.0), 0.0)   # 8 m/s from 045
WIND_5 = (0.0, -5.0, 0.0)                                       # 5 m/s from the east
GPS_OUT = (20.0, 60.0)          # GPS lost at 20 s for 60 s
PITOT_FREEZE_S = 10.0
CASES = {
    "calm-heading": ("heading.yaml", None, ()),
    "calm-speed-up": ("envelope/speed-up.yaml", None, ()),
    "calm-climbing-turn": ("envelope/climbing-turn.yaml", None, ()),
    "calm-turn-30": ("envelope/turn-30.yaml", None, ()),
    "wind-8": ("heading.yaml", WIND_8, ()),
    "gps-lost": ("heading.yaml", WIND_5, (SensorFault("gps", "lost", *GPS_OUT),)),
    "pitot-frozen": ("envelope/speed-up.yaml", None,
                     (SensorFault("pitot", "freeze", PITOT_FREEZE_S),)),
    "loaded-150": ("heading.yaml", None, ()),
    "gusty": ("envelope/gusty-changes.yaml", None, ()),
}
#: the plant's loading per case (the controller's model and the estimator keep the
#: nominal one)
LOADING = {"loaded-150": PlantLoading(payload_kg=150.0, cg_x_m=0.08)}


def fly_shadowed(mission_file: str, wind=None, faults=(), seed: int = 0,
                 config="realistic", out=None, stop_after_s=None, loading=None,
                 tuning=None):
    """Fly a mission with sensors and the estimator alongside; the ShadowPlant."""
    mission = load_mission(MISSIONS / mission_file)
    if loading is not None:
        mission = dataclasses.replace(mission, plant=loading)
    if wind is not None:
        mission = dataclasses.replace(
            mission, initial=dataclasses.replace(mission.initial, wind_ned_mps=tuple(wind)))
    out = Path(out or tempfile.mkdtemp(prefix="estimator-figures-"))
    plant = ShadowPlant(make_plant(run_dir=out / ".jsbsim"),
                        SensorSuite(config, seed=seed, faults=faults),
                        Estimator(config, tuning=tuning))
    fly(mission, out, plant=plant, plots=False, stop_after_s=stop_after_s)
    return plant


def state_errors(shadow, skip_s: float = 0.0) -> dict:
    """RMS and max of each floored state's error (user units) after ``skip_s``."""
    err = shadow.errors()
    keep = err["t_s"] >= skip_s
    out = {}
    for name in FLOORS:
        e = err["x"][keep, STATE_NAMES.index(name)]
        if name not in ("vt", "h"):
            e = np.degrees(e)
        out[name] = {"rms": float(np.sqrt(np.mean(e * e))), "max": float(np.max(np.abs(e)))}
    return out


def case_figures(name: str, seed: int) -> dict:
    """Fly one case and measure its figures."""
    mission_file, wind, faults = CASES[name]
    t0 = time.perf_counter()
    shadow = fly_shadowed(mission_file, wind, faults, seed, loading=LOADING.get(name))
    err = shadow.errors()
    t = err["t_s"]
    fig = {"case": name, "seed": seed, "mission": mission_file,
           "errors": state_errors(shadow), "flown_s": float(t[-1])}
    wind_h = np.hypot(err["wind"][:, 0], err["wind"][:, 1])
    fig["wind_error_max_after_60s_mps"] = float(np.max(wind_h[t >= 60.0]))
    fig["wind_mps"] = float(np.mean(np.hypot(*np.array([r["wind_true"][:2]
                                                         for r in shadow.rows]).T)))
    flags = {}
    for r in shadow.rows:
        for k, v in r["flags"].items():
            flags[f"{k}:{v}"] = flags.get(f"{k}:{v}", 0) + 1
    fig["flagged_periods"] = flags
    if name == "gps-lost":
        end = sum(GPS_OUT)
        k = int(np.argmin(np.abs(t - (end - 0.5))))   # the last period without GPS
        fig["gps_lost_position_error_m"] = float(np.hypot(*err["x"][k, 9:11]))
        fig["gps_lost_max_position_error_m"] = float(np.max(np.hypot(
            err["x"][:, 9], err["x"][:, 10])[(t >= GPS_OUT[0]) & (t <= end)]))
    if name == "pitot-frozen":
        since = [r["since"].get("pitot") for r in shadow.rows
                 if r["flags"].get("pitot") == "frozen"]
        fig["pitot_detected_after_s"] = (None if not since
                                         else float(min(since)) - PITOT_FREEZE_S)
        after = t >= PITOT_FREEZE_S
        e_vt = err["x"][after, 0]
        fig["vt_error_after_freeze_rms_mps"] = float(np.sqrt(np.mean(e_vt * e_vt)))
        fig["vt_error_after_freeze_max_mps"] = float(np.max(np.abs(e_vt)))
    fig["wall_s"] = time.perf_counter() - t0
    return fig


def main(argv=None) -> int:
    """Fly the cases, print one line each, write ``estimator_figures.json``; exit 0."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--case", choices=sorted(CASES), action="append",
                    help="a case to fly (repeatable; default: all)")
    ap.add_argument("--seeds", type=int, default=1, help="fly each case with seeds 0..N-1")
    ap.add_argument("--out", type=Path, default=Path("."),
                    help="directory for estimator_figures.json (default: .)")
    args = ap.parse_args(argv)
    figures = []
    for name in args.case or list(CASES):
        for seed in range(args.seeds):
            fig = case_figures(name, seed)
            figures.append(fig)
            e = fig["errors"]
            text = " ".join(f"{n} {e[n]['rms']:.3f}" for n in FLOORS)
            extra = {k: v for k, v in fig.items() if k.startswith(("gps_lost", "pitot_",
                                                                    "vt_error", "wind_"))
                     and not isinstance(v, dict)}
            print(f"{name} seed {seed}: RMS {text}; "
                  + ", ".join(f"{k} {v:.3f}" if v is not None else f"{k} none"
                              for k, v in extra.items()), flush=True)
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "estimator_figures.json"
    path.write_text(json.dumps({"floors": FLOORS, "cases": figures}, indent=1))
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
