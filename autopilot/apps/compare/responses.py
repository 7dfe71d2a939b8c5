"""Part 3 of ``autopilot compare``: steps and doublets, model and JSBSim side by side.

Each input of :data:`autopilot.apps.compare.names.RESPONSE_INPUTS` is stepped and
doubleted from each side's own trim at the scenario's cruise point: the model
through the controller's RK4 rollout (:func:`autopilot.apps.compare.prediction.rollout`),
JSBSim by advancing the plant; the state deviations from trim are compared in user
units.
"""

from __future__ import annotations

import numpy as np

from autopilot.apps.compare.names import (
    RESPONSE_DT_S,
    RESPONSE_DURATION_S,
    RESPONSE_INPUTS,
    RESPONSE_START_S,
    STATE_KEYS,
)
from autopilot.apps.compare.prediction import rollout, state_error_user
from autopilot.core.errors import PlantHealthError
from autopilot.core.states import NX


def response_plan(kind: str, amplitude: float, half_s: float, n: int, dt_s: float):
    """Input deviation per interval: a step at ``RESPONSE_START_S`` or a doublet there."""
    t = np.arange(n) * dt_s
    on = t >= RESPONSE_START_S - 1e-9
    if kind == "step":
        return np.where(on, amplitude, 0.0)
    first = on & (t < RESPONSE_START_S + half_s - 1e-9)
    second = (t >= RESPONSE_START_S + half_s - 1e-9) & (t < RESPONSE_START_S + 2 * half_s
                                                          - 1e-9)
    return np.where(first, amplitude, 0.0) - np.where(second, amplitude, 0.0)


def responses(model, plant, h_m: float = 1000.0, vt_mps: float = 45.0) -> dict:
    """Steps and doublets of each input from each side's own trim at (h, vt) (the
    scenario's cruise point; the c172p's by default).

    Returns
    -------
    dict
        {input: {"step"/"doublet": {amplitude, t_s, model, plant (state deviations from
        trim in user units, {state key: list}), rms_diff}}}.
    """
    n = int(round(RESPONSE_DURATION_S / RESPONSE_DT_S))
    xm0, um0 = model.trim(vt_mps=vt_mps, h_m=h_m)
    out = {}
    for name, amp, half_s in RESPONSE_INPUTS:
        j = ("thtl", "de", "da", "dr").index(name)
        out[name] = {}
        for kind in ("step", "doublet"):
            du = response_plan(kind, amp, half_s, n, RESPONSE_DT_S)
            Um = np.tile(um0, (n, 1))
            Um[:, j] += du
            Xm = rollout(model, xm0, Um, RESPONSE_DT_S, 2)
            xp0 = plant.reset(h_m=h_m, vt_mps=vt_mps)
            up0 = plant.trim_controls()
            Xp = np.full((n + 1, NX), np.nan)
            Xp[0] = xp0
            try:
                for k in range(n):
                    u = up0.copy()
                    u[j] += du[k]
                    Xp[k + 1] = plant.advance(RESPONSE_DT_S, u)
            except PlantHealthError:
                pass
            dm = state_error_user(Xm, xm0[None, :])
            dp = state_error_user(Xp, xp0[None, :])
            diff = dm - dp
            out[name][kind] = {
                "amplitude": amp, "unit": "throttle" if name == "thtl" else "deg",
                "t_s": (np.arange(n + 1) * RESPONSE_DT_S).tolist(),
                "model": {k: dm[:, s].tolist() for s, k in enumerate(STATE_KEYS)},
                "plant": {k: dp[:, s].tolist() for s, k in enumerate(STATE_KEYS)},
                "rms_diff": {k: float(np.sqrt(np.nanmean(diff[:, s] ** 2)))
                             for s, k in enumerate(STATE_KEYS)}}
    return out


__all__ = ["response_plan", "responses"]
