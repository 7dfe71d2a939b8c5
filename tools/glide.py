"""Measure the c172p's engine-out glide on JSBSim: glide ratio and sink against airspeed.

Usage, from the repository root with the package installed (``pip install -e .``)::

    python tools/glide.py                     # 30..48 m/s from 1500 m; glide.json in runs/
    python tools/glide.py --vt 41 42 43 --out /tmp/glide

For each true airspeed the plant (:class:`autopilot.plant.JSBSimPlant`, JSBSim's c172p)
is trimmed straight and level at ``--h`` m and that airspeed, the engine is failed
(``JSBSimPlant.fail_engine``: magnetos off, the propeller stops), and a plain
controller independent of the MPC flies the glide at 120 Hz: the elevator holds the
airspeed (a pitch loop inside an airspeed PI), the ailerons hold the wings level and
the rudder the sideslip at 0 (both with integral action).  After ``--settle-s`` seconds the glide
ratio is measured over ``--window-s`` seconds as the horizontal path flown over the
height lost (still air: equal to lift over drag), with the mean sink rate, alpha and
the largest airspeed error in the window.  The best glide is the vertex of a parabola
fitted to the ratios of the three airspeeds around the best measured one.

Writes ``glide.json`` (every figure, the command line, the settings) and prints a
table.  The controller's glide speed (``autopilot.mission.targets.BEST_GLIDE_VT_MPS``) and
docs/jsbsim-c172p.md, "Loading, engine failure, glide", cite this tool's figures.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

from autopilot.core import bounds as limits
from autopilot.core.states import ALPHA, BETA, DA, DE, DR, PHI, THETA, THTL, VT, XN, YE, H, P, Q
from autopilot.plant import JSBSimPlant

#: the elevator's airspeed hold, a pitch-attitude loop inside an airspeed loop: the
#: pitch command drops by KV deg per m/s too slow (plus KI deg per m/s s), and the
#: elevator (S-L, + nose down) moves KTH deg per deg of pitch above the command and KQ
#: deg per deg/s of pitch rate.  Found by trial: from the trim to the glide within
#: ~30 s, then the airspeed within 0.05 m/s (an airspeed-only PI excited the phugoid)
KV_DEG_PER_MPS = 1.0
KI_DEG_PER_MPS_S = 0.1
KTH_DEG_PER_DEG = 2.0
KQ_DEG_PER_DPS = 1.0
#: the pitch command's start, below the level trim's pitch, deg (a glide descends)
PITCH_START_DEG = -6.0
#: the ailerons (S-L, + left roll) hold the wings level: per deg of bank, per deg/s of
#: roll rate and per deg s of bank (the integral takes the roll trim)
KPHI_DEG_PER_DEG = 0.5
KP_ROLL_DEG_PER_DPS = 0.1
KI_PHI_DEG_PER_DEG_S = 0.1
#: the rudder (S-L, + nose left) holds the sideslip at 0: per deg and per deg s
KBETA_DEG_PER_DEG = 1.0
KI_BETA_DEG_PER_DEG_S = 0.5
CONTROL_HZ = 120


def fly_glide(plant: JSBSimPlant, vt_mps: float, h_m: float, settle_s: float,
              window_s: float) -> dict:
    """Fail the engine at (h_m, vt_mps) and fly the glide; the window's figures.

    Returns
    -------
    dict
        ``vt_mps`` (held), ``glide_ratio``, ``sink_mps``, ``alpha_deg``, ``de_deg``
        (the mean elevator, S-L),
        ``max_abs_dvt_mps``, ``h_start_m`` / ``h_end_m`` of the window.
    """
    plant.reset(h_m=h_m, vt_mps=vt_mps)
    u = plant.trim_controls()
    u[THTL] = 0.0
    plant.fail_engine()
    dt = 1.0 / CONTROL_HZ
    i_vt = i_phi = i_beta = 0.0
    n_settle, n_window = round(settle_s * CONTROL_HZ), round(window_s * CONTROL_HZ)
    rows, des = [], []
    x = plant.state()
    de0 = u[DE]
    theta0_deg = math.degrees(x[THETA]) + PITCH_START_DEG
    for k in range(n_settle + n_window + 1):
        err = vt_mps - x[VT]  # positive: too slow, lower the nose
        i_vt += err * dt
        theta_cmd = theta0_deg - KV_DEG_PER_MPS * err - KI_DEG_PER_MPS_S * i_vt
        u[DE] = de0 + KTH_DEG_PER_DEG * (math.degrees(x[THETA]) - theta_cmd) \
            + KQ_DEG_PER_DPS * math.degrees(x[Q])
        phi_deg, beta_deg = math.degrees(x[PHI]), math.degrees(x[BETA])
        i_phi += phi_deg * dt
        i_beta += beta_deg * dt
        u[DA] = KPHI_DEG_PER_DEG * phi_deg + KP_ROLL_DEG_PER_DPS * math.degrees(x[P]) \
            + KI_PHI_DEG_PER_DEG_S * i_phi
        u[DR] = -KBETA_DEG_PER_DEG * beta_deg - KI_BETA_DEG_PER_DEG_S * i_beta
        u = np.clip(u, limits.U_MIN, limits.U_MAX)
        if k >= n_settle:
            rows.append(x.copy())
            des.append(u[DE])
        if k == n_settle + n_window:
            break
        x = plant.advance(dt, u)
    X = np.array(rows)
    path_m = float(np.sum(np.hypot(np.diff(X[:, XN]), np.diff(X[:, YE]))))
    lost_m = float(X[0, H] - X[-1, H])
    return {"vt_mps": vt_mps, "glide_ratio": path_m / lost_m,
            "sink_mps": lost_m / window_s,
            "alpha_deg": float(np.degrees(np.mean(X[:, ALPHA]))),
            "de_deg": float(np.mean(des)),
            "max_abs_dvt_mps": float(np.max(np.abs(X[:, VT] - vt_mps))),
            "h_start_m": float(X[0, H]), "h_end_m": float(X[-1, H])}


def best_glide(rows: list[dict]) -> dict:
    """The vertex of a parabola through the best measured ratio and its neighbours."""
    vt = np.array([r["vt_mps"] for r in rows])
    ratio = np.array([r["glide_ratio"] for r in rows])
    order = np.argsort(vt)
    vt, ratio = vt[order], ratio[order]
    k = int(np.argmax(ratio))
    k = min(max(k, 1), len(vt) - 2) if len(vt) >= 3 else k
    if len(vt) < 3:
        return {"vt_mps": float(vt[k]), "glide_ratio": float(ratio[k]), "fit": None}
    sel = slice(k - 1, k + 2)
    a, b, c = np.polyfit(vt[sel], ratio[sel], 2)
    if a >= 0:  # no maximum among the three: the best measured one
        return {"vt_mps": float(vt[k]), "glide_ratio": float(ratio[k]), "fit": None}
    v = -b / (2 * a)
    return {"vt_mps": float(v), "glide_ratio": float(np.polyval([a, b, c], v)),
            "fit": [float(a), float(b), float(c)]}


def main(argv=None) -> int:
    """Run the sweep; exit 0."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--vt", type=float, nargs="+",
                    default=[30, 32, 34, 36, 38, 40, 41, 41.5, 42, 42.5, 43, 44, 46, 48],
                    help="true airspeeds to glide at, m/s")
    ap.add_argument("--h", type=float, default=1500.0, help="where the engine fails, m")
    ap.add_argument("--settle-s", type=float, default=40.0)
    ap.add_argument("--window-s", type=float, default=120.0)
    ap.add_argument("--out", type=Path, default=None,
                    help="directory for glide.json (default runs/glide-<timestamp>)")
    args = ap.parse_args(argv)
    out = args.out or Path("runs") / f"glide-{time.strftime('%Y%m%d-%H%M%S')}"
    out.mkdir(parents=True, exist_ok=True)
    plant = JSBSimPlant(run_dir=out / ".jsbsim")
    rows = []
    print(f"{'vt m/s':>7} {'L/D':>6} {'sink m/s':>9} {'alpha deg':>10} {'de deg':>7} "
          f"{'max|dvt|':>9} {'h window m':>14}")
    for v in args.vt:
        r = fly_glide(plant, float(v), args.h, args.settle_s, args.window_s)
        rows.append(r)
        print(f"{r['vt_mps']:7.1f} {r['glide_ratio']:6.2f} {r['sink_mps']:9.2f} "
              f"{r['alpha_deg']:10.2f} {r['de_deg']:7.2f} {r['max_abs_dvt_mps']:9.3f} "
              f"{r['h_start_m']:6.0f}-{r['h_end_m']:<6.0f}", flush=True)
    best = best_glide(rows)
    print(f"best glide: {best['vt_mps']:.1f} m/s, glide ratio {best['glide_ratio']:.2f}")
    result = {"command": " ".join(["python", "tools/glide.py", *(argv or sys.argv[1:])]),
              "h_m": args.h, "settle_s": args.settle_s, "window_s": args.window_s,
              "gains": {"kv_deg_per_mps": KV_DEG_PER_MPS, "ki_deg_per_mps_s": KI_DEG_PER_MPS_S,
                        "kth_deg_per_deg": KTH_DEG_PER_DEG, "kq_deg_per_dps": KQ_DEG_PER_DPS},
              "rows": rows, "best": best}
    (out / "glide.json").write_text(json.dumps(result, indent=2) + "\n")
    print(f"written: {out / 'glide.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
