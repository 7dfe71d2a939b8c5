"""The estimator's cost per control period (floor: 0.3 ms median).

Usage, from the repository root with the package installed (``pip install -e .``)::

    python tools/bench_estimator.py                    # bench_estimator.json in .
    python tools/bench_estimator.py --out /tmp/b --replays 5

Flies missions/heading.yaml (120 s, the paper's heading change, today's controller
on the true state) with realistic sensors and records every control period's
measurements and applied control; then replays them into a fresh
:class:`autopilot.estimation.Estimator` ``--replays`` times and times each
``update`` (all of a 0.5 s period's work: 50 IMU predictions, 10 aerodynamic-aid
updates, 2-3 GPS fixes, 10 each of barometer, pitot and magnetometer, the output
predictor, and the Python around them) with ``time.perf_counter``.  The first
update (alignment) and the first replay (compilation, caches) are not counted.
Also times the sensor suite's ``observe`` on the same truth.  Writes
``bench_estimator.json``: the statistics in ms, the machine and the load.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

from autopilot.apps.bench.measure import code_version, loadavg, machine_info, stats
from autopilot.estimation import Estimator
from autopilot.estimation.shadow import ShadowPlant
from autopilot.flight import fly, make_plant
from autopilot.mission import load_mission
from autopilot.sensors import SensorSuite
from autopilot.sensors.truth import advance_traced

MISSION = Path(__file__).resolve().parents[1] / "missions" / "heading.yaml"
FLOOR_MS = 0.3


class _Recording(Estimator):
    """An Estimator that keeps what it was given (for the replays)."""

    def __init__(self, *a, **kw):
        super().__init__(*a, **kw)
        self.inputs = []

    def update(self, m, u_applied):
        """Record, then estimate."""
        self.inputs.append((m, u_applied.copy()))
        return super().update(m, u_applied)


class _TracePlant(ShadowPlant):
    """A ShadowPlant that also keeps the truth traces (for timing the suite)."""

    def advance(self, seconds, u=None):
        """Step, keep the trace, then do what a ShadowPlant does with it."""
        trace = advance_traced(self._plant, seconds, u)
        self.traces.append(trace)
        est = self.estimator.update(self.suite.observe(trace), self._plant.commanded())
        self.rows.append({"flags": dict(est.flags)})
        return trace["x"][-1].copy()


def record(seed: int):
    """Fly the mission; the recorded estimator inputs and truth traces."""
    out = Path(tempfile.mkdtemp(prefix="bench-estimator-"))
    est = _Recording("realistic")
    plant = _TracePlant(make_plant(run_dir=out / ".jsbsim"),
                        SensorSuite("realistic", seed=seed), est, preroll_s=0.0)
    plant.traces = []
    fly(load_mission(MISSION), out, plant=plant, plots=False)
    return est.inputs, plant.traces


def time_updates(inputs, replays: int) -> list[float]:
    """ms per update over ``replays`` replays into fresh estimators (first replay and
    each replay's alignment left out)."""
    out = []
    for r in range(replays + 1):
        est = Estimator("realistic")
        for k, (m, u) in enumerate(inputs):
            t0 = time.perf_counter()
            est.update(m, u)
            dt = (time.perf_counter() - t0) * 1e3
            if r > 0 and k > 0:
                out.append(dt)
    return out


def time_observe(traces, replays: int) -> list[float]:
    """ms per ``SensorSuite.observe`` on the recorded traces."""
    out = []
    for r in range(replays + 1):
        suite = SensorSuite("realistic", seed=r)
        for tr in traces:
            t0 = time.perf_counter()
            suite.observe(tr)
            if r > 0:
                out.append((time.perf_counter() - t0) * 1e3)
    return out


def main(argv=None) -> int:
    """Record, replay, time, write ``bench_estimator.json``; exit 0."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--replays", type=int, default=3, help="timed replays (default 3)")
    ap.add_argument("--seed", type=int, default=0, help="the sensors' seed")
    ap.add_argument("--out", type=Path, default=Path("."),
                    help="directory for bench_estimator.json (default: .)")
    args = ap.parse_args(argv)
    load_before = loadavg()
    inputs, traces = record(args.seed)
    update_ms = time_updates(inputs, args.replays)
    observe_ms = time_observe(traces, args.replays)
    result = {
        "what": "Estimator.update per 0.5 s control period, realistic sensors, "
                "missions/heading.yaml",
        "periods": len(inputs), "replays": args.replays,
        "update_ms": stats(update_ms), "floor_median_ms": FLOOR_MS,
        "meets_floor": bool(stats(update_ms)["median"] <= FLOOR_MS),
        "observe_ms": stats(observe_ms),
        "machine": machine_info(), "loadavg_before": load_before, "loadavg_after": loadavg(),
        "code": code_version(),
    }
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "bench_estimator.json"
    path.write_text(json.dumps(result, indent=1))
    u, o = result["update_ms"], result["observe_ms"]
    print(f"Estimator.update: median {u['median']:.3f} ms, p95 {u['p95']:.3f}, max "
          f"{u['max']:.3f} over {len(update_ms)} periods (floor {FLOOR_MS} ms median); "
          f"SensorSuite.observe: median {o['median']:.3f} ms")
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
