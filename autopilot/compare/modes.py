"""Part 4 of ``autopilot compare``: the model's modes against JSBSim's FGLinearization.

Each named mode is compared by its frequency (the eigenvalue's magnitude, the model
issue's guard) and its damping (the real part: the decay rate), so a mode whose
magnitude matches while it decays at another rate shows (issue 19: the phugoid at 35
m/s, magnitude within 0.1 %, real part -0.020 against JSBSim's -0.032).
"""

from __future__ import annotations

import math

import numpy as np

from autopilot.compare.names import (
    FT_TO_M,
    MODE_REL_LIMIT,
    NAMED_MODES,
    SPIRAL_ABS_LIMIT_PER_S,
    TRIM_H_M,
)
from autopilot.errors import AutopilotError
from autopilot.states import NX

#: the FGLinearization states the modes are taken on, in autopilot.model.modes'
#: MODE_STATES order
KEPT_STATES = ("Vt", "Alpha", "Theta", "Q", "Beta", "Phi", "P", "R")


class _GivenJacobian:
    """A stand-in model whose ``jacobians`` return a given A (for mode labelling)."""

    def __init__(self, A12: np.ndarray):
        self._A = A12

    def jacobians(self, x, u):
        """Return the stored A and a zero B."""
        return self._A, np.zeros((NX, 4))


def jsbsim_modes(plant, vt_mps: float, h_m: float = TRIM_H_M) -> dict:
    """JSBSim's own linearization at a fresh trim, labelled like the model's modes.

    The plant is reset (trimmed) at (vt_mps, h_m) and ``jsbsim.FGLinearization`` taken
    about it; every state but the 8 of :data:`KEPT_STATES` is dropped (the rpm of each
    propeller, Psi, Latitude, Longitude and Alt: docs/jsbsim-c172p.md, Modes at 45
    m/s), Vt is converted from ft/s to m/s (a similarity transform: the eigenvalues do
    not change), and the 8 states, in the order of
    ``autopilot.model.modes.MODE_STATES``, go through the same labelling as the model.
    FGLinearization leaves JSBSim's integration suspended; it is resumed here.

    Returns
    -------
    dict
        As ``AircraftModel.modes``: named modes and ``eigenvalues``.
    """
    import jsbsim

    from autopilot.model.modes import MODE_STATES
    from autopilot.model.modes import modes as label_modes

    plant.reset(h_m=h_m, vt_mps=vt_mps)
    dt_s = plant.fdm.get_delta_t()
    try:
        lin = jsbsim.FGLinearization(plant.fdm)
    finally:
        # FGLinearization returns with integration suspended (measured: dt = 0 after it,
        # so every later advance() stood still); give the plant its step back
        if plant.fdm.integration_suspended():
            plant.fdm.resume_integration()
        if plant.fdm.get_delta_t() != dt_s:
            plant.fdm.set_dt(dt_s)
    names = list(lin.x_names)
    missing = [nm for nm in KEPT_STATES if nm not in names]
    if missing:
        raise AutopilotError(f"FGLinearization states {names}: missing {missing}; expected "
                             "JSBSim 1.3.3's Vt Alpha Theta Q Beta Phi P Psi R Latitude "
                             "Longitude Alt (and an Rpm per propeller)")
    keep = [names.index(nm) for nm in KEPT_STATES]
    A = np.asarray(lin.system_matrix, float)[np.ix_(keep, keep)]
    S = np.ones(8)
    S[0] = FT_TO_M
    A = (S[:, None] * A) / S[None, :]
    A12 = np.zeros((NX, NX))
    A12[np.ix_(list(MODE_STATES), list(MODE_STATES))] = A
    return label_modes(_GivenJacobian(A12), np.zeros(NX), np.zeros(4))


def _c(z) -> list:
    return [float(np.real(z)), float(np.imag(z))]


def damping_ratio(z: complex) -> float:
    """The damping ratio of an eigenvalue, -Re / |z| (1 for a real decaying mode)."""
    return float(-z.real / abs(z)) if abs(z) > 0 else 0.0


def mode_comparison(model_modes: dict, jsb_modes: dict) -> dict:
    """Named-mode agreement of one trim: frequency and damping, and the guards.

    The model issue's guard is on the magnitude |z| (the natural frequency) and the
    stability (the sign of the real part); the damping, the real part (the decay
    rate), is compared too and reported beside it, within the same 10 % or not,
    without entering the guard.

    Parameters
    ----------
    model_modes, jsb_modes : dict
        Named eigenvalues (``AircraftModel.modes``, :func:`jsbsim_modes`).

    Returns
    -------
    dict
        {mode: {model [re, im], jsbsim [re, im], ok, and for the spiral
        abs_err_per_s; for the other modes rel_err_magnitude (|z|, the frequency),
        rel_err_damping (|Re| against JSBSim's), damping_ratio {model, jsbsim},
        damping_within_limit, same_stability}} and ``score``: the worst guard error
        / limit (<= 1 passes).
    """
    out, score = {}, 0.0
    for name in NAMED_MODES:
        if name not in model_modes or name not in jsb_modes:
            out[name] = {"model": None, "jsbsim": None, "ok": False}
            score = math.inf
            continue
        ours, theirs = model_modes[name], jsb_modes[name]
        row = {"model": _c(ours), "jsbsim": _c(theirs)}
        if name == "spiral":
            err = abs(ours.real - theirs.real)
            row["abs_err_per_s"] = err
            row["ok"] = bool(err < SPIRAL_ABS_LIMIT_PER_S)
            score = max(score, err / SPIRAL_ABS_LIMIT_PER_S)
        else:
            err = abs(abs(ours) - abs(theirs)) / abs(theirs)
            err_d = abs(ours.real - theirs.real) / abs(theirs.real) if theirs.real else (
                math.inf if ours.real else 0.0)
            same = bool(np.sign(ours.real) == np.sign(theirs.real))
            row["rel_err_magnitude"] = err
            row["rel_err_damping"] = err_d
            row["damping_ratio"] = {"model": damping_ratio(ours),
                                    "jsbsim": damping_ratio(theirs)}
            row["damping_within_limit"] = bool(err_d < MODE_REL_LIMIT)
            row["same_stability"] = same
            row["ok"] = bool(err < MODE_REL_LIMIT and same)
            score = max(score, err / MODE_REL_LIMIT if same else math.inf)
        out[name] = row
    out["score"] = score
    return out


def model_modes_at(model, vt_mps: float, h_m: float = TRIM_H_M) -> dict:
    """The model's named modes at its own straight-and-level trim."""
    x, u = model.trim(vt_mps=vt_mps, h_m=h_m)
    return model.modes(x, u)
