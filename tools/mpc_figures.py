"""Print the INL-MPC figures on the controller's own model that no command of the CLI prints.

    python tools/mpc_figures.py        (about 11 s)

All of it runs on the controller's own model of the c172p (no JSBSim), with the paper's
settings and engine_lag_s = 0, since the plant here is the 12-state model itself:

1. the first climb step: iterations, the plan's climb and throttle, and the nonlinear
   rollout of the plan minus its linear prediction at 10 s, per state;
2. the RK4 rollout's error against a 64-sub-step reference for 1, 2, 3 (default),
   4 and 8 sub-steps, in a doublet from a rolling, pitching state;
3. the closed loop with the model as the plant: the paper's climb, heading change
   and turn;
4. the QP's accuracy: the applied controls of a 60 s closed-loop climb against the
   same loop solved with OSQP to eps 1e-8 without polishing or screening.

tests/control/test_mpc_c172.py asserts bounds on each of these.
"""

import argparse
import math

import numpy as np

from autopilot.control.mpc import INLMPC, MPCSettings
from autopilot.control.mpc.settings import paper_target
from autopilot.core.states import ANGLE_STATES, BETA, DA, DE, PHI, PSI, STATE_NAMES, VT, H
from autopilot.model import model_for

MODEL = model_for("c172p")
X0, U0 = MODEL.trim(vt_mps=45.0, h_m=1000.0)


def fly(tgt, seconds, **settings):
    """Closed loop with the model as the plant (RK4, 16 sub-steps per dT)."""
    ctrl = INLMPC(MODEL, MPCSettings(engine_lag_s=0.0, **settings))
    x, u, xs, us = X0.copy(), U0.copy(), [X0.copy()], []
    for _ in range(int(seconds / ctrl.s.dt_s)):
        u, _ = ctrl.step(x, u, tgt)
        x = MODEL.rollout(x, u[None, :], ctrl.s.dt_s, 16)[0][-1]
        xs.append(x)
        us.append(u)
    return np.array(xs), np.array(us)


def main(argv=None):
    argparse.ArgumentParser(description="Print the INL-MPC figures on the controller's own model "
                            "that no command of the CLI prints (about 11 s).").parse_args(argv)
    # 1. the first climb step
    _, d = INLMPC(MODEL, MPCSettings(engine_lag_s=0.0)).step(X0, U0, paper_target("climb"))
    diff = MODEL.rollout(X0, d.u_plan, 0.5, 64)[0][-1] - d.x_pred[-1]
    print(f"1. first climb step: {d.iterations} iterations, plan climbs "
          f"{d.x_pred[-1, H] - X0[H]:.1f} m, throttle {U0[0]:.3f} -> "
          f"{d.u_plan[:, 0].max():.3f}; nonlinear - linear at 10 s:")
    print("   " + "  ".join(
        f"{n} {math.degrees(v) if n in ANGLE_STATES or n in 'pqr' else v:+.3f}"
        for n, v in zip(STATE_NAMES, diff, strict=True)))
    # 2. rollout sub-steps
    x0 = X0.copy()
    x0[6], x0[7] = 0.3, 0.1
    U = np.tile(U0, (20, 1))
    U[2:6, DA] += 8.0
    U[6:10, DA] -= 8.0
    U[4:8, DE] -= 3.0
    U[:, 0] = 0.9
    ref = MODEL.rollout(x0, U, 0.5, 64)[0]
    print("2. rollout error against 64 sub-steps (vt m/s, angles deg, rates deg/s, pos m):")
    for n in (1, 2, 3, 4, 8):
        e = np.abs(MODEL.rollout(x0, U, 0.5, n)[0] - ref)
        print(f"   {n} sub-steps: {e[:, 0].max():.4f}  {np.degrees(e[:, 1:6].max()):.4f}  "
              f"{np.degrees(e[:, 6:9].max()):.4f}  {e[:, 9:].max():.3f}")
    # 3. closed loop on the own model
    t = np.arange(301) * 0.5
    xs, _ = fly(paper_target("climb"), 150.0)
    i = np.flatnonzero(xs[:, H] >= 1499.0)[0]
    print(f"3. climb: 1499 m at {t[i]:.1f} s, then |h - 1500| <= "
          f"{np.abs(xs[t[:len(xs)] >= t[i] + 30, H] - 1500).max():.2f} m, "
          f"max |dvt| {np.abs(xs[:, VT] - 45).max():.2f} m/s")
    xs, _ = fly(paper_target("heading"), 60.0)
    e = np.degrees(np.abs(xs[:, PSI] - math.pi / 2))
    print(f"   heading: within 1 deg from {t[np.flatnonzero(e >= 1)[-1] + 1]:.1f} s, "
          f"max |dh| {np.abs(xs[:, H] - 1000).max():.2f} m")
    xs, _ = fly(paper_target("turn"), 60.0)
    e = np.degrees(np.abs(xs[:, PHI] - math.radians(15)))
    print(f"   turn: within 1 deg from {t[np.flatnonzero(e >= 1)[-1] + 1]:.1f} s, "
          f"max |dh| {np.abs(xs[:, H] - 1000).max():.2f} m, max |beta| "
          f"{np.degrees(np.abs(xs[:, BETA])).max():.3f} deg")
    # 4. QP accuracy
    _, u_default = fly(paper_target("climb"), 60.0)
    _, u_tight = fly(paper_target("climb"), 60.0, osqp_polish=False, osqp_eps_abs=1e-8,
                     osqp_eps_rel=1e-8, osqp_max_iter=200000, state_screen_margin=1e9)
    rng = MPCSettings().u_max - MPCSettings().u_min
    print(f"4. applied controls, default QP solve vs eps 1e-8: max "
          f"{np.max(np.abs(u_default - u_tight) / rng):.1e} of each input's range")


if __name__ == "__main__":
    main()
