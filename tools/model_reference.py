"""Write tests/data/model_reference.npz: the model's outputs at seeded states.

The compiled model (issue 13) must reproduce the physics it replaced.  This tool was
run once on the last commit with the pure-Python/numpy model (27ad909, "Ctrl-C during
an OSQP solve is no longer lost") and its output is committed; tests/test_model_compiled.py
compares today's model against it.  Re-running it on a later commit regenerates the
reference from the compiled model (only do that for a deliberate physics change).

    python tools/model_reference.py [OUT.npz]
"""

import argparse
import math
import subprocess
from pathlib import Path

import numpy as np

from autopilot.limits import U_MAX, U_MIN
from autopilot.model import C172Model
from autopilot.model.engine_lag import EngineLagModel

OUT = Path(__file__).resolve().parents[1] / "tests" / "data" / "model_reference.npz"
N_POINTS = 200
SEED = 20261215
#: points whose Jacobians are stored (the file stays small)
N_JAC = 40
#: ModelOptions switches compared one at a time (each off)
SWITCHES = ("alpha_dot", "propwash", "prop_torque", "gyroscopic", "p_factor",
            "thrust_offset", "moment_transfer")


def envelope_points(n, seed):
    """Seeded states and controls across the envelope (and a little past its edges)."""
    rng = np.random.default_rng(seed)
    d = math.radians
    X = np.zeros((n, 12))
    X[:, 0] = rng.uniform(28, 68, n)
    X[:, 1] = rng.uniform(d(-6), d(16), n)
    X[:, 2] = rng.uniform(d(-10), d(10), n)
    X[:, 3] = rng.uniform(d(-60), d(60), n)
    X[:, 4] = X[:, 1] + rng.uniform(d(-8), d(8), n)
    X[:, 5] = rng.uniform(-math.pi, 3 * math.pi, n)
    X[:, 6:9] = rng.uniform(-0.5, 0.5, (n, 3))
    X[:, 9:11] = rng.uniform(-1e4, 1e4, (n, 2))
    X[:, 11] = rng.uniform(50, 4500, n)
    U = rng.uniform(U_MIN - [0.05, 1, 1, 1], U_MAX + [0.05, 1, 1, 1], (n, 4))
    return X, U


def main(argv=None):
    p = argparse.ArgumentParser(description="Write the model's outputs at seeded states "
                                "(the compiled model's reference).")
    p.add_argument("out", nargs="?", default=str(OUT), help=f"the .npz (default {OUT})")
    out = Path(p.parse_args(argv).out)
    X, U = envelope_points(N_POINTS, SEED)
    m = C172Model()
    A, B = m.jacobians(X[:N_JAC], U[:N_JAC])
    lag = EngineLagModel(m, 1.3)
    X13 = np.column_stack([X, np.clip(U[:, 0] + 0.1 * np.sin(np.arange(N_POINTS)), 0, 1)])
    A13, B13 = lag.jacobians(X13[:N_JAC], U[:N_JAC])
    # a rollout of a varying plan from a trim, as the controller does it (at 27ad909:
    # the list-arithmetic RK4 on f_scalar; since then the model's compiled rollout)
    x_trim, u_trim = m.trim(45.0, 1000.0)
    rng = np.random.default_rng(SEED + 1)
    plan = u_trim + rng.uniform(-1, 1, (20, 4)) * [0.1, 2.0, 2.0, 2.0]
    X_roll, F_roll = lag.rollout(np.append(x_trim, u_trim[0]), plan, 0.5, 3)
    data = dict(
        X=X, U=U, F=m.f(X, U),
        F_scalar=np.array([m.f_scalar(x.tolist(), u.tolist()) for x, u in zip(X, U, strict=True)]),
        ACC=m.accelerations(X, U), A=A, B=B,
        X13=X13, F13=lag.f(X13, U), A13=A13, B13=B13,
        x_trim=x_trim, u_trim=u_trim, plan=plan, X_roll=X_roll, F_roll=F_roll,
        switches=np.array(SWITCHES),
        commit=np.array(subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True,
                                       text=True).stdout.strip()))
    prop = m.propulsion(X, U)
    for k, v in prop.items():
        data["prop_" + k] = v
    for name in SWITCHES:
        data["F_no_" + name] = C172Model(**{name: False}).f(X, U)
    out.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(out, **data)
    print(f"wrote {out} ({N_POINTS} points, commit {data['commit']})")


if __name__ == "__main__":
    main()
