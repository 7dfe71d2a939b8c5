"""Part 4 of ``autopilot compare``: the model's modes against JSBSim's FGLinearization.

Each named mode is compared as a flight dynamicist reads it: an oscillatory mode
(lambda = sigma +- j omega_d) by its natural frequency omega_n = |lambda| and its
damping ratio zeta = -sigma / omega_n, a real mode by its time constant tau =
-1 / sigma (:func:`modal`).  The model's acceptance guards are on omega_n (the magnitude),
the stability and the spiral's real part; a mode whose frequency matches while it is
damped differently shows in its zeta error (the phugoid at 35 m/s: zeta 0.067
against JSBSim's 0.109), reported beside the guards and not one of them.
"""

from __future__ import annotations

import math

import numpy as np

from autopilot.apps.compare.guards import guard, same_sign, score_of
from autopilot.apps.compare.names import (
    MODE_REL_LIMIT,
    NAMED_MODES,
    OSCILLATORY_MODES,
    SPIRAL_ABS_LIMIT_PER_S,
    TRIM_H_M,
)
from autopilot.core.errors import AutopilotError
from autopilot.core.states import NX
from autopilot.core.units import M_PER_FT as FT_TO_M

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


def modal(z) -> dict:
    """A mode's figures from its eigenvalue.

    A complex pair lambda = sigma +- j omega_d by its natural frequency omega_n =
    |lambda| (rad/s) and damping ratio zeta = -sigma / omega_n (0 undamped, < 0
    divergent); a real eigenvalue sigma by its time constant tau = -1 / sigma (s;
    negative for a divergent mode: the time to grow by e).

    Parameters
    ----------
    z : complex or None

    Returns
    -------
    dict
        ``omega_n_radps`` and ``zeta``, or ``tau_s``; {} for None.
    """
    if z is None:
        return {}
    z = complex(z)
    if abs(z.imag) > 1e-9:
        wn = abs(z)
        return {"omega_n_radps": wn, "zeta": -z.real / wn}
    return {"tau_s": -1.0 / z.real if z.real != 0.0 else math.inf}


def _rel(a, b):
    """(a - b) / |b|, signed; NaN when either is missing."""
    if a is None or b is None or not b:
        return math.nan
    return (a - b) / abs(b)


def _stability(a, b) -> dict:
    """The same-stability guard: ``a`` (the model's zeta or tau) of ``b``'s sign."""
    return {"value": a, "reference": b, "limit": "same sign as JSBSim's",
            "ok": same_sign(a, b)}


def _mode_row(name: str, ours, theirs) -> dict:
    """One named mode: both sides' figures, the errors and the guards."""
    mo, mj = modal(ours), modal(theirs)
    row = {"model": None if ours is None else _c(ours),
           "jsbsim": None if theirs is None else _c(theirs),
           "figures": {"model": mo, "jsbsim": mj}}
    if name in OSCILLATORY_MODES:
        err = _rel(mo.get("omega_n_radps"), mj.get("omega_n_radps"))
        row["omega_n_rel_err"] = err
        zm, zj = mo.get("zeta"), mj.get("zeta")
        row["zeta_err"] = math.nan if zm is None or zj is None else zm - zj
        row["guards"] = {"omega_n": guard(abs(err), MODE_REL_LIMIT),
                         "stability": _stability(zm, zj)}
    elif name == "roll":
        err = _rel(mo.get("tau_s"), mj.get("tau_s"))
        row["tau_rel_err"] = err
        row["guards"] = {"tau": guard(abs(err), MODE_REL_LIMIT),
                         "stability": _stability(mo.get("tau_s"), mj.get("tau_s"))}
    else:   # the spiral: often near zero, where a time constant is ill-conditioned
        err = math.nan if ours is None or theirs is None else ours.real - theirs.real
        row["sigma_err_per_s"] = err
        row["guards"] = {"sigma": guard(abs(err), SPIRAL_ABS_LIMIT_PER_S)}
    row["ok"] = all(g["ok"] for g in row["guards"].values())
    return row


def mode_comparison(model_modes: dict, jsb_modes: dict) -> dict:
    """Named-mode agreement of one trim, in natural frequency, damping ratio and time
    constant, and the model's acceptance guards.

    An oscillatory mode (short period, phugoid, Dutch roll) is guarded on its natural
    frequency omega_n = |lambda| (within 10 % of JSBSim's) and its stability (a damping
    ratio of JSBSim's sign); its damping ratio error is reported, not guarded.  The
    roll on its time constant (within 10 %) and stability; the spiral on its real part
    (within 0.01 1/s).  A mode missing on either side fails its guards.

    Parameters
    ----------
    model_modes, jsb_modes : dict
        Named eigenvalues (``AircraftModel.modes``, :func:`jsbsim_modes`).

    Returns
    -------
    dict
        {mode: {model, jsbsim ([re, im] or None), figures {model, jsbsim} (from
        :func:`modal`), the errors (``omega_n_rel_err`` and ``zeta_err``,
        ``tau_rel_err`` or ``sigma_err_per_s``), guards {name: {value, limit, ok}},
        ok}} and ``score``: the worst guard value / limit (<= 1 passes; inf for a
        failed stability guard or a missing mode).
    """
    out, score = {}, 0.0
    for name in NAMED_MODES:
        row = _mode_row(name, model_modes.get(name), jsb_modes.get(name))
        for g in row["guards"].values():
            if isinstance(g["limit"], str):
                score = max(score, 0.0 if g["ok"] else math.inf)
            else:
                score = max(score, score_of(g["value"], g["limit"]))
        out[name] = row
    out["score"] = score
    return out


def model_modes_at(model, vt_mps: float, h_m: float = TRIM_H_M) -> dict:
    """The model's named modes at its own straight-and-level trim."""
    x, u = model.trim(vt_mps=vt_mps, h_m=h_m)
    return model.modes(x, u)
