"""The truth the sensors sample: one record per JSBSim step (120 Hz).

A truth record is one element of a numpy structured array of :data:`TRUTH_DTYPE`;
a trace (one control period, JSBSim step by JSBSim step) is a 1-D array of them, so
``trace["x"]`` is an (n, 12) array and ``trace["t_s"]`` its times.  Fields:

``t_s``
    simulation time, s;
``x``
    the controller's 12 states exactly as ``JSBSimPlant.state()`` gives them
    (``autopilot.core.states``: vt, alpha, beta, phi, theta, psi, p, q, r, xN, yE, h; SI,
    radians; p, q, r relative to the earth);
``v_ned_mps``
    the velocity over the ground, north, east, down;
``f_body_mps2``
    the specific force at the CG in body axes: every force but gravity, over the
    mass (what an accelerometer at the CG measures; in level unaccelerated flight
    about (0, 0, -g));
``omega_body_rps``
    the body rates relative to inertial space (what a gyro measures; they differ
    from x's p, q, r by the earth's rotation, 7.29e-5 rad/s);
``wind_ned_mps``
    the wind the aircraft is in (steady wind plus turbulence), north, east, down,
    the direction the air moves toward.

:func:`read_truth` reads one record from a :class:`autopilot.plant.JSBSimPlant`
through ``plant.get`` (the reference; in flight the plant stage records them itself,
:class:`autopilot.plant.truth.TruthRecorder`, and a test checks the two agree);
:func:`advance_traced` steps the plant through one control period with that recorder
and returns the trace, the record before the first step included.

Why f = F/m (docs/sensors.md, "The truth"): JSBSim's FGAccelerations computes the
body acceleration as Force / Mass and adds gravity on its own
(src/models/FGAccelerations.cpp), so ``forces/fb[xyz]-total-lbs`` over
``inertia/mass-slugs`` is the non-gravitational acceleration, in ft/s^2.  The test
``tests/plant/test_truth.py`` checks it against the ground velocity's rate of change.
"""

from __future__ import annotations

import numpy as np

from autopilot.core import props as jp
from autopilot.plant import FT_TO_M
from autopilot.plant.truth import (
    F_BODY_PROPS,
    OMEGA_PROPS,
    TRUTH_DTYPE,
    V_NED_PROPS,
    WIND_PROPS,
    TruthRecorder,
)

_V_NED, _F_BODY, _OMEGA_I, _WIND = V_NED_PROPS, F_BODY_PROPS, OMEGA_PROPS, WIND_PROPS


def read_truth(plant) -> np.ndarray:
    """The truth record of the plant now.

    Parameters
    ----------
    plant : autopilot.plant.JSBSimPlant
        Read through ``plant.state()``, ``plant.t_s`` and ``plant.get`` only.

    Returns
    -------
    numpy.ndarray
        A 0-d structured array of :data:`TRUTH_DTYPE` (index it by field name:
        ``rec["x"]``, ``rec["f_body_mps2"]``).

    Notes
    -----
    lbf / slug is ft/s^2, so the specific force is ``F_lbs / m_slugs * 0.3048`` m/s^2.
    A JSBSim step integrates first and then computes the forces at the new state
    (the model order of src/FGFDMExec.h, ``eModels``: FGPropagate first,
    FGAccelerations last), so state and forces of a record are of one instant: the
    specific force matches the central difference of the ground velocity around it
    to 0.004 m/s^2 RMS (tests/plant/test_truth.py).
    """
    rec = np.zeros((), dtype=TRUTH_DTYPE)
    rec["t_s"] = plant.t_s
    rec["x"] = plant.state()
    get = plant.get
    rec["v_ned_mps"] = [get(n) * FT_TO_M for n in _V_NED]
    mass_slugs = get(jp.INERTIA_MASS_SLUGS)
    rec["f_body_mps2"] = [get(n) / mass_slugs * FT_TO_M for n in _F_BODY]
    rec["omega_body_rps"] = [get(n) for n in _OMEGA_I]
    rec["wind_ned_mps"] = [get(n) * FT_TO_M for n in _WIND]
    return rec


def advance_traced(plant, seconds: float, u=None) -> np.ndarray:
    """Step the plant JSBSim step by JSBSim step and record the truth at every step.

    Parameters
    ----------
    plant : autopilot.plant.JSBSimPlant
    seconds : float
        How long (one control period); rounded to whole JSBSim steps (at least one).
    u : array_like, optional
        ``plant.apply(u)`` first (held over the period, as ``plant.advance`` does).

    Returns
    -------
    numpy.ndarray, shape (n_steps + 1,)
        Records of :data:`TRUTH_DTYPE`: the plant before the first step, then after
        every step.  Consecutive periods share their boundary record.

    Raises
    ------
    autopilot.core.errors.PlantHealthError
        As ``plant.advance`` (a NaN state, ground contact).
    """
    if u is not None:
        plant.apply(u)
    rec = TruthRecorder(plant)
    hook = plant.step_hook
    rec.install()
    try:
        plant.advance(float(seconds))
    finally:
        plant.step_hook = hook
    return rec.take()


def steady_history(rec, seconds: float, dt_s: float = 1.0 / 120.0) -> np.ndarray:
    """A trace of steady straight flight that ends in the record ``rec``.

    For starting an estimator before a flight's clock starts (what a real one has
    done on the ground and in the climb): a trimmed aircraft has flown ``seconds``
    at constant velocity, attitude, rates, forces and wind; only the position and
    the time differ, extrapolated back along the ground velocity.

    Parameters
    ----------
    rec : numpy.ndarray
        A record of :data:`TRUTH_DTYPE` (a trimmed, unaccelerated state).
    seconds : float
        Length of the history, s (> 0).
    dt_s : float
        Spacing (JSBSim's step by default).

    Returns
    -------
    numpy.ndarray
        Records from ``t_s - seconds`` to ``t_s`` (``rec`` itself last).
    """
    n = max(1, int(round(float(seconds) / dt_s)))
    back_s = (np.arange(n + 1)[::-1] * dt_s)
    trace = np.repeat(np.asarray(rec, dtype=TRUTH_DTYPE).reshape(1), n + 1)
    trace["t_s"] = float(rec["t_s"]) - back_s
    v = np.asarray(rec["v_ned_mps"], dtype=float)
    trace["x"][:, 9] = rec["x"][9] - v[0] * back_s
    trace["x"][:, 10] = rec["x"][10] - v[1] * back_s
    trace["x"][:, 11] = rec["x"][11] + v[2] * back_s
    return trace


__all__ = ["advance_traced", "read_truth", "steady_history"]
