"""Model against plant: where the controller's C172Model and JSBSim's c172p disagree.

``autopilot compare [--log DIR] [--out DIR]`` (issue 6) runs five parts and writes
``summary.json``, ``plots/*.png`` and a printed table:

1. derivatives -- the model's accelerations and state derivative against JSBSim's at
   seeded states across the envelope and at the states of a flown log, the plant put
   at each state with its engine settled (:meth:`JSBSimPlant.set_state`);
2. prediction -- from states along the log, the logged controls replayed open loop
   through the controller's own RK4 rollout (``autopilot.mpc.linearize``, the
   settings' ``dt_s`` and ``substeps``) and through JSBSim re-initialized at the same
   state, for hp * dT = 10 s: RMS and max error against look-ahead time;
3. responses -- steps and doublets of throttle, elevator, aileron and rudder from each
   side's own trim (45 m/s, 1000 m), model and plant side by side;
4. modes -- the model's eigenvalues against ``jsbsim.FGLinearization`` at trims of 35,
   45 and 55 m/s at 1000 m, on the submatrix without Rpm0, Psi, Latitude, Longitude
   and Alt (docs/jsbsim-c172p.md, Modes at 45 m/s);
5. simplifications -- parts 1, 2 and 4 again for a model with each ``ModelOptions``
   effect switched off, against the full model.

How the plant is put into a state, and what that leaves unmatched, is in
:data:`PLANT_INIT_NOTE` (also written into summary.json) and docs/compare.md.
"""

from __future__ import annotations

import dataclasses
import math
import time
from pathlib import Path

import numpy as np

from autopilot import jsbsim_props as jp
from autopilot.compare.probe import accelerations, state_derivative
from autopilot.errors import AutopilotError, PlantHealthError
from autopilot.flightlog import INPUT_COLUMNS, read_run_log, write_json_atomic
from autopilot.limits import U_MAX, U_MIN
from autopilot.mission import STATE_KEY_OF
from autopilot.model import C172Model, ModelOptions
from autopilot.mpc.linearize import rk4_rollout
from autopilot.mpc.settings import MPCSettings
from autopilot.states import (
    NX,
    PSI,
    STATE_NAMES,
    from_user_units,
    to_user_units,
    wrap_pi,
)

#: the body accelerations compared in part 1, with their units
ACCEL_KEYS = ("udot_mps2", "vdot_mps2", "wdot_mps2", "pdot_radps2", "qdot_radps2",
              "rdot_radps2")
#: the 12 state-derivative components of part 1 (SI units)
XDOT_KEYS = ("vt_dot_mps2", "alpha_dot_radps", "beta_dot_radps", "phi_dot_radps",
             "theta_dot_radps", "psi_dot_radps", "p_dot_radps2", "q_dot_radps2",
             "r_dot_radps2", "xN_dot_mps", "yE_dot_mps", "h_dot_mps")
#: the log's state columns (user units: deg, deg/s), in state order
STATE_KEYS = tuple(STATE_KEY_OF[n] for n in STATE_NAMES)

#: the model issue's derivative guards: median and p95 of |model - JSBSim|,
#: 0.1 / 0.5 m/s^2 for udot..wdot and 0.02 / 0.1 rad/s^2 for pdot..rdot
MEDIAN_LIMIT = {k: (0.1 if k.endswith("mps2") else 0.02) for k in ACCEL_KEYS}
P95_LIMIT = {k: (0.5 if k.endswith("mps2") else 0.1) for k in ACCEL_KEYS}
#: the model issue's mode guards: oscillatory modes and roll within 10 % in magnitude
#: with the same stability; the spiral within 0.01 1/s absolute
MODE_REL_LIMIT = 0.10
SPIRAL_ABS_LIMIT_PER_S = 0.01
NAMED_MODES = ("short_period", "phugoid", "dutch_roll", "roll", "spiral")

#: trims of part 4 (issue 6: at least 35, 45 and 55 m/s at 1000 m)
MODE_TRIMS_MPS = (35.0, 45.0, 55.0)
TRIM_H_M = 1000.0
RESPONSE_VT_MPS = 45.0

#: FGLinearization states dropped before the eigenvalues (docs/jsbsim-c172p.md, Modes)
JSBSIM_DROPPED_STATES = ("Rpm0", "Psi", "Latitude", "Longitude", "Alt")
FT_TO_M = 0.3048

#: FGPropulsion's switch that stops fuel burn (JSBSim property catalogue).  Every
#: set_state settle runs the engine for SETTLE_S seconds: measured, 200 envelope states
#: burned enough fuel to move wdot at trim by 0.024 m/s^2 (0.09 after a whole compare).

#: engine settling time at each state, s (docs/jsbsim-c172p.md, Propulsion, thrust t95 ~ 3 s; 4 s
#: as tools/model_vs_plant.py used for the model issue's numbers)
SETTLE_S = 4.0

#: part 3: input, amplitude (S-L units: throttle fraction, surface degrees), doublet
#: half-period in s (longer for throttle: its thrust lags with t63 ~ 1.5 s,
#: docs/jsbsim-c172p.md, Propulsion)
RESPONSE_INPUTS = (("thtl", 0.1, 2.0), ("de", 1.0, 1.0), ("da", 1.0, 1.0),
                   ("dr", 2.0, 1.0))
RESPONSE_STATES = {"thtl": ("vt", "alpha", "theta", "h"), "de": ("vt", "alpha", "q", "theta"),
                   "da": ("phi", "p", "r", "beta"), "dr": ("beta", "r", "p", "phi")}
RESPONSE_DURATION_S = 20.0
RESPONSE_START_S = 1.0
RESPONSE_DT_S = 0.1

PLANT_INIT_NOTE = (
    "The plant is put into each state by JSBSimPlant.set_state: JSBSim's initial "
    "condition (h, phi, theta, psi, air-relative u/v/w from vt, alpha, beta, and p, q, "
    "r) through run_ic, then the airframe frozen (FGPropagate and FGAccelerations off) "
    f"for {SETTLE_S:g} s while the engine rpm settles at that throttle and airspeed, "
    "then run_ic once more to restart the integrators (docs/jsbsim-c172p.md, Propulsion). "
    "Unmatched: the engine rpm is the settled value, not the rpm the flight had (after "
    "a throttle change the real engine lags, t63 ~ 1.5 s); JSBSim's alpha-dot and "
    "beta-dot start from the converged derivative at that state, not from the flight's "
    "history; the plant's multi-step integrators restart; the compare plant flies in "
    "still air, so a log flown in wind or turbulence shows them as mismatch; the compare "
    "plant's fuel is frozen at the default loading (the model's constant mass), so the "
    "fuel the flight burned is not reproduced.")


# ---------------------------------------------------------------------------------
# small helpers
# ---------------------------------------------------------------------------------

def switchable_options() -> tuple[str, ...]:
    """Names of the ``ModelOptions`` switches that turn a modelled effect off.

    Returns
    -------
    tuple of str
        Every boolean field of :class:`autopilot.model.ModelOptions` (alpha_dot,
        propwash, prop_torque, gyroscopic, p_factor, thrust_offset, moment_transfer).
    """
    return tuple(f.name for f in dataclasses.fields(ModelOptions)
                 if isinstance(f.default, bool) and f.default)


def _rollout(model, x0, U, dt_s, substeps):
    """The controller's own RK4 rollout (the model's compiled one when it has it)."""
    if hasattr(model, "rollout"):
        return model.rollout(x0, U, dt_s, substeps)[0]
    return rk4_rollout(model.f, x0, U, dt_s, substeps)


def _stats(err: np.ndarray, keys) -> dict:
    """Median, p95 and max of |err| per column, keyed by ``keys``."""
    a = np.abs(np.asarray(err, dtype=float))
    return {k: {"median": float(np.median(a[:, j])), "p95": float(np.percentile(a[:, j], 95)),
                "max": float(a[:, j].max())} for j, k in enumerate(keys)}


def _state_error_user(x_model: np.ndarray, x_plant: np.ndarray) -> np.ndarray:
    """Model minus plant in user units (deg, deg/s, m, m/s); psi wrapped to (-180, 180]."""
    d = np.asarray(x_model, float) - np.asarray(x_plant, float)
    d[..., PSI] = wrap_pi(d[..., PSI])
    return np.stack([to_user_units(n, d[..., i]) for i, n in enumerate(STATE_NAMES)], -1)


# ---------------------------------------------------------------------------------
# the log
# ---------------------------------------------------------------------------------

def load_log(log_dir) -> dict:
    """Read a run directory's ``flight.csv`` into SI states and controls.

    Parameters
    ----------
    log_dir : str or Path
        A directory written by ``autopilot fly``.

    Returns
    -------
    dict
        ``t_s`` (n,), ``x`` (n, 12) in SI/radians, ``u`` (n, 4) [thtl, de_deg, da_deg,
        dr_deg] (the controls applied from each row's time on), ``dt_s`` (the log's
        control period) and ``dir``.

    Raises
    ------
    AutopilotError
        If the directory, its flight.csv or the needed columns are missing, or the log
        has fewer than two rows.
    """
    log_dir = Path(log_dir)
    csv_path = log_dir / "flight.csv"
    data = read_run_log(log_dir, "--log ")
    need = ("t_s",) + STATE_KEYS + INPUT_COLUMNS
    missing = [c for c in need if c not in data]
    if missing:
        raise AutopilotError(f"--log {csv_path}: missing columns {', '.join(missing)}; "
                             "allowed: a flight.csv written by 'autopilot fly'")
    t = data["t_s"]
    x = np.stack([from_user_units(n, data[k]) for n, k in zip(STATE_NAMES, STATE_KEYS,
                                                               strict=True)], axis=1)
    u = np.stack([data[c] for c in INPUT_COLUMNS], axis=1)
    ok = np.all(np.isfinite(x), axis=1) & np.all(np.isfinite(u), axis=1) & np.isfinite(t)
    t, x, u = t[ok], x[ok], u[ok]
    if t.size < 2:
        raise AutopilotError(f"--log {csv_path}: {t.size} usable rows; allowed: a flight "
                             "log with at least two control steps")
    return {"t_s": t, "x": x, "u": u, "dt_s": float(np.median(np.diff(t))),
            "dir": str(log_dir)}


def fly_default_log(out_dir, mission_path=None) -> Path:
    """Fly ``missions/tour.yaml`` (headless, quiet, no plots) into ``out_dir``.

    Parameters
    ----------
    out_dir : str or Path
        Run directory for the flight (``flight.csv``, ``summary.json``).
    mission_path : str or Path, optional
        Another mission file; default the repository's tour.

    Returns
    -------
    pathlib.Path
        ``out_dir``.
    """
    from autopilot.flight import fly
    from autopilot.mission import load_mission

    if mission_path is None:
        mission_path = Path(__file__).resolve().parents[2] / "missions" / "tour.yaml"
    mission = load_mission(mission_path)
    fly(mission, out_dir, plots=False, progress=None)
    return Path(out_dir)


# ---------------------------------------------------------------------------------
# part 1: derivatives
# ---------------------------------------------------------------------------------

def sample_states(n: int, seed: int):
    """Seeded states and controls across the envelope.

    vt 30..65 m/s, alpha -4..12 deg, beta +-8 deg, bank +-45 deg, flight-path angle
    +-5 deg (theta = alpha + gamma), heading 0..360 deg, rates +-0.3 rad/s, h 200..3000 m,
    controls uniform within ``autopilot.limits.U_MIN..U_MAX``.

    Parameters
    ----------
    n : int
        Number of samples.
    seed : int
        Seed of numpy's default generator.

    Returns
    -------
    X : numpy.ndarray, shape (n, 12)
    U : numpy.ndarray, shape (n, 4)
    """
    rng = np.random.default_rng(seed)
    d = math.radians
    X = np.zeros((n, NX))
    X[:, 0] = rng.uniform(30.0, 65.0, n)
    X[:, 1] = rng.uniform(d(-4.0), d(12.0), n)
    X[:, 2] = rng.uniform(d(-8.0), d(8.0), n)
    X[:, 3] = rng.uniform(d(-45.0), d(45.0), n)
    X[:, 4] = X[:, 1] + rng.uniform(d(-5.0), d(5.0), n)
    X[:, 5] = rng.uniform(0.0, 2.0 * math.pi, n)
    X[:, 6:9] = rng.uniform(-0.3, 0.3, (n, 3))
    X[:, 11] = rng.uniform(200.0, 3000.0, n)
    U = rng.uniform(U_MIN, U_MAX, (n, 4))
    return X, U


def freeze_fuel(plant) -> None:
    """Stop the plant's fuel burn: it keeps the default loading, the model's mass.

    Parameters
    ----------
    plant : JSBSimPlant
    """
    plant.set(jp.PROP_FUEL_FREEZE, 1)


def plant_derivatives(plant, X, U, settle_s: float = SETTLE_S):
    """JSBSim's accelerations and state derivative at each (x, u), engine settled.

    Parameters
    ----------
    plant : autopilot.plant.JSBSimPlant
        A plant that has been ``reset`` once.
    X : array_like, shape (n, 12)
    U : array_like, shape (n, 4)
    settle_s : float
        Engine settling time per state, s.

    Returns
    -------
    acc : numpy.ndarray, shape (n, 6)
        [udot, vdot, wdot] m/s^2, [pdot, qdot, rdot] rad/s^2 (``JSBSimPlant.accelerations``).
    xdot : numpy.ndarray, shape (n, 12)
        ``JSBSimPlant.state_derivative`` (SI).

    Notes
    -----
    The plant's fuel is frozen first (:func:`freeze_fuel`).
    """
    freeze_fuel(plant)
    X = np.asarray(X, float)
    U = np.asarray(U, float)
    acc = np.zeros((X.shape[0], 6))
    xdot = np.zeros((X.shape[0], NX))
    for i in range(X.shape[0]):
        plant.set_state(X[i], U[i], settle_s=settle_s)
        acc[i] = accelerations(plant)
        xdot[i] = state_derivative(plant)
    return acc, xdot


def derivative_stats(model, X, U, acc_plant, xdot_plant=None) -> dict:
    """Median, p95 and max of |model - JSBSim| per component.

    Parameters
    ----------
    model : C172Model
    X, U : array_like, shapes (n, 12), (n, 4)
    acc_plant : array_like, shape (n, 6)
        From :func:`plant_derivatives`.
    xdot_plant : array_like, shape (n, 12), optional
        From :func:`plant_derivatives`; adds the state-derivative statistics.

    Returns
    -------
    dict
        ``accelerations``: {key in ``ACCEL_KEYS``: {median, p95, max}} and, with
        ``xdot_plant``, ``state_derivative``: {key in ``XDOT_KEYS``: ...}; ``n``.
    """
    X = np.asarray(X, float)
    U = np.asarray(U, float)
    out = {"n": int(X.shape[0]), "accelerations": _stats(
        model.accelerations(X, U)[:, :6] - np.asarray(acc_plant), ACCEL_KEYS)}
    if xdot_plant is not None:
        d = model.f(X, U) - np.asarray(xdot_plant)
        out["state_derivative"] = _stats(d, XDOT_KEYS)
    return out


def derivative_guard(stats: dict) -> dict:
    """The model issue's derivative guards on one :func:`derivative_stats` result.

    Returns
    -------
    dict
        {``<key>_median`` / ``<key>_p95``: {value, limit, ok}} for every acceleration,
        plus ``score``: the largest value / limit (<= 1 passes every guard).
    """
    g, score = {}, 0.0
    for k, s in stats["accelerations"].items():
        for what, lim in (("median", MEDIAN_LIMIT[k]), ("p95", P95_LIMIT[k])):
            v = s[what]
            g[f"{k}_{what}"] = {"value": v, "limit": lim, "ok": bool(v < lim)}
            score = max(score, v / lim)
    g["score"] = score
    return g


# ---------------------------------------------------------------------------------
# part 2: prediction over the horizon
# ---------------------------------------------------------------------------------

def start_indices(n_rows: int, n_steps: int, max_starts: int | None) -> np.ndarray:
    """Rows that can start a full horizon of ``n_steps`` logged controls, evenly spread."""
    last = n_rows - 1 - n_steps
    if last < 0:
        return np.zeros(0, dtype=int)
    idx = np.arange(last + 1)
    if max_starts is not None and idx.size > max_starts:
        idx = np.unique(np.round(np.linspace(0, last, max_starts)).astype(int))
    return idx


def plant_predictions(plant, log: dict, starts, n_steps: int, settle_s: float = SETTLE_S):
    """JSBSim from each start state, re-initialized there, under the logged controls.

    Parameters
    ----------
    plant : JSBSimPlant
    log : dict
        From :func:`load_log`.
    starts : array_like of int
        Start rows.
    n_steps : int
        Control periods per horizon.
    settle_s : float

    Returns
    -------
    numpy.ndarray, shape (len(starts), n_steps + 1, 12)
        Plant states (NaN after a plant-health event).  The fuel is frozen
        (:func:`freeze_fuel`).
    """
    freeze_fuel(plant)
    dt = log["dt_s"]
    out = np.full((len(starts), n_steps + 1, NX), np.nan)
    for j, i in enumerate(starts):
        out[j, 0] = plant.set_state(log["x"][i], log["u"][i], settle_s=settle_s)
        try:
            for k in range(n_steps):
                out[j, k + 1] = plant.advance(dt, log["u"][i + k])
        except PlantHealthError:
            pass
    return out


def model_predictions(model, log: dict, starts, n_steps: int, substeps: int,
                      engine_lag_s: float = 0.0) -> np.ndarray:
    """The controller's rollout from each start state under the logged controls.

    With ``engine_lag_s`` > 0 the rollout is the controller's 13-state model
    (``autopilot.model.engine_lag``): its effective throttle at each start is what the
    controller's observer would hold there, the lag run over the logged throttle from
    the first row (taken as settled).

    Returns
    -------
    numpy.ndarray, shape (len(starts), n_steps + 1, 12)
    """
    dt = log["dt_s"]
    if engine_lag_s <= 0:
        return np.stack([_rollout(model, log["x"][i], log["u"][i:i + n_steps], dt, substeps)
                         for i in starts])
    from autopilot.model.engine_lag import EngineLagModel

    lag = EngineLagModel(model, engine_lag_s)
    thtl = log["u"][:, 0]
    decay = math.exp(-dt / engine_lag_s)
    eff = np.empty(len(thtl))
    eff[0] = thtl[0]
    for k in range(len(thtl) - 1):
        eff[k + 1] = thtl[k] + (eff[k] - thtl[k]) * decay
    return np.stack([_rollout(lag, np.append(log["x"][i], eff[i]), log["u"][i:i + n_steps],
                              dt, substeps)[:, :NX] for i in starts])


def prediction_stats(X_model, X_ref) -> dict:
    """RMS and max over starts of |model - reference| per look-ahead step and state.

    Returns
    -------
    dict
        ``rms`` and ``max``: {state key (user units): list over look-ahead steps}.
    """
    e = _state_error_user(X_model, X_ref)           # (starts, steps+1, 12)
    valid = np.all(np.isfinite(e), axis=2)
    rms, mx = {}, {}
    for s, key in enumerate(STATE_KEYS):
        col = np.where(valid, e[:, :, s], np.nan)
        rms[key] = np.sqrt(np.nanmean(col ** 2, axis=0)).tolist()
        mx[key] = np.nanmax(np.abs(col), axis=0).tolist()
    return {"rms": rms, "max": mx}


def prediction_score(stats: dict, x_typ_user: dict, k: int = -1) -> float:
    """RMS over the 12 states of (RMS error at look-ahead step k) / typical deviation."""
    r = [stats["rms"][key][k] / x_typ_user[key] for key in STATE_KEYS]
    return float(math.sqrt(np.mean(np.square(r))))


def _x_typ_user() -> dict:
    """MPCSettings' typical deviations in user units, keyed like the log columns."""
    typ = MPCSettings().x_typ
    return {key: float(to_user_units(n, typ[i])) for i, (n, key) in
            enumerate(zip(STATE_NAMES, STATE_KEYS, strict=True))}


# ---------------------------------------------------------------------------------
# part 3: steps and doublets
# ---------------------------------------------------------------------------------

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


def responses(model, plant) -> dict:
    """Steps and doublets of each input from each side's own trim at 45 m/s, 1000 m.

    Returns
    -------
    dict
        {input: {"step"/"doublet": {amplitude, t_s, model, plant (state deviations from
        trim in user units, {state key: list}), rms_diff}}}.
    """
    n = int(round(RESPONSE_DURATION_S / RESPONSE_DT_S))
    xm0, um0 = model.trim(vt_mps=RESPONSE_VT_MPS, h_m=TRIM_H_M)
    out = {}
    for name, amp, half_s in RESPONSE_INPUTS:
        j = ("thtl", "de", "da", "dr").index(name)
        out[name] = {}
        for kind in ("step", "doublet"):
            du = response_plan(kind, amp, half_s, n, RESPONSE_DT_S)
            Um = np.tile(um0, (n, 1))
            Um[:, j] += du
            Xm = _rollout(model, xm0, Um, RESPONSE_DT_S, 2)
            xp0 = plant.reset(h_m=TRIM_H_M, vt_mps=RESPONSE_VT_MPS)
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
            dm = _state_error_user(Xm, xm0[None, :])
            dp = _state_error_user(Xp, xp0[None, :])
            diff = dm - dp
            out[name][kind] = {
                "amplitude": amp, "unit": "throttle" if name == "thtl" else "deg",
                "t_s": (np.arange(n + 1) * RESPONSE_DT_S).tolist(),
                "model": {k: dm[:, s].tolist() for s, k in enumerate(STATE_KEYS)},
                "plant": {k: dp[:, s].tolist() for s, k in enumerate(STATE_KEYS)},
                "rms_diff": {k: float(np.sqrt(np.nanmean(diff[:, s] ** 2)))
                             for s, k in enumerate(STATE_KEYS)}}
    return out


# ---------------------------------------------------------------------------------
# part 4: modes
# ---------------------------------------------------------------------------------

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
    about it; states Rpm0, Psi, Latitude, Longitude and Alt are dropped (docs/jsbsim-c172p.md,
    Modes at 45 m/s), Vt is converted from ft/s to m/s (a similarity transform: the
    eigenvalues do not change), and the remaining 8 states, which are in the order of
    ``autopilot.model.modes.MODE_STATES``, go through the same labelling as the model.
    FGLinearization leaves JSBSim's integration suspended; it is resumed here.

    Returns
    -------
    dict
        As ``C172Model.modes``: named modes and ``eigenvalues``.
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
    keep = [i for i, nm in enumerate(names) if nm not in JSBSIM_DROPPED_STATES]
    A = np.asarray(lin.system_matrix, float)[np.ix_(keep, keep)]
    kept = [names[i] for i in keep]
    if kept != ["Vt", "Alpha", "Theta", "Q", "Beta", "Phi", "P", "R"]:
        raise AutopilotError(f"FGLinearization states {names}: expected JSBSim 1.3.3's "
                             "Vt Alpha Theta Q Rpm0 Beta Phi P Psi R Latitude Longitude Alt")
    S = np.ones(8)
    S[0] = FT_TO_M
    A = (S[:, None] * A) / S[None, :]
    A12 = np.zeros((NX, NX))
    A12[np.ix_(list(MODE_STATES), list(MODE_STATES))] = A
    return label_modes(_GivenJacobian(A12), np.zeros(NX), np.zeros(4))


def _c(z) -> list:
    return [float(np.real(z)), float(np.imag(z))]


def mode_comparison(model_modes: dict, jsb_modes: dict) -> dict:
    """Named-mode agreement of one trim under the model issue's guards.

    Returns
    -------
    dict
        {mode: {model [re, im], jsbsim [re, im], rel_err_magnitude or abs_err_per_s,
        ok}} and ``score``: the worst error / limit (<= 1 passes).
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
            same = bool(np.sign(ours.real) == np.sign(theirs.real))
            row["rel_err_magnitude"] = err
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


# ---------------------------------------------------------------------------------
# the whole comparison
# ---------------------------------------------------------------------------------

def run_compare(out_dir, log_dir=None, *, n_envelope: int = 200, seed: int = 3,
                max_log_states: int | None = 400, max_starts: int | None = 300,
                plots: bool = True, fly_mission=None) -> dict:
    """Run all five parts and write ``summary.json`` and plots into ``out_dir``.

    Parameters
    ----------
    out_dir : str or Path
        Output directory (created); must not hold a summary.json already.
    log_dir : str or Path, optional
        A flown run directory; default: fly ``missions/tour.yaml`` into
        ``out_dir/flight`` first.
    n_envelope : int
        Seeded envelope samples for part 1.
    seed : int
        Their seed.
    max_log_states : int or None
        At most this many log rows (evenly spread) for part 1; None: all.
    max_starts : int or None
        At most this many start states (evenly spread) for parts 2 and 5.
    plots : bool
        Write the PNGs into ``out_dir/plots``.
    fly_mission : str or Path, optional
        Mission flown when no ``log_dir`` is given (default the tour).

    Returns
    -------
    dict
        The summary as written.

    Raises
    ------
    AutopilotError
        On a bad log directory or output directory.
    """
    t_wall0 = time.perf_counter()
    out_dir = Path(out_dir)
    if out_dir.exists() and not out_dir.is_dir():
        raise AutopilotError(f"--out {out_dir}: exists and is not a directory; allowed: "
                             "a new or empty directory")
    if (out_dir / "summary.json").exists():
        raise AutopilotError(f"--out {out_dir}: already holds a summary.json; allowed: a "
                             "new directory, so no earlier result is overwritten")
    if log_dir is not None:
        log = load_log(log_dir)  # validate before anything heavy runs
    out_dir.mkdir(parents=True, exist_ok=True)
    timings = {}
    flown = log_dir is None
    if flown:
        t0 = time.perf_counter()
        log = load_log(fly_default_log(out_dir / "flight", fly_mission))
        timings["fly_s"] = time.perf_counter() - t0

    from autopilot.plant import JSBSimPlant

    settings = MPCSettings()
    horizon_s = settings.hp * settings.dt_s
    n_steps = int(round(horizon_s / log["dt_s"]))
    starts = start_indices(len(log["t_s"]), n_steps, max_starts)
    if starts.size == 0:
        raise AutopilotError(f"--log {log['dir']}: {len(log['t_s'])} rows at dT = "
                             f"{log['dt_s']:g} s; allowed: a log longer than the horizon "
                             f"hp * dT = {horizon_s:g} s")
    full = C172Model()
    ablated = {name: C172Model(**{name: False}) for name in switchable_options()}
    plant = JSBSimPlant(run_dir=out_dir / ".jsbsim")
    plant.reset(h_m=TRIM_H_M, vt_mps=RESPONSE_VT_MPS)

    # part 1
    t0 = time.perf_counter()
    Xe, Ue = sample_states(n_envelope, seed)
    acc_e, xdot_e = plant_derivatives(plant, Xe, Ue)
    rows = np.arange(len(log["t_s"]))
    if max_log_states is not None and rows.size > max_log_states:
        rows = np.unique(np.round(np.linspace(0, rows.size - 1, max_log_states)).astype(int))
    Xl, Ul = log["x"][rows], log["u"][rows]
    acc_l, xdot_l = plant_derivatives(plant, Xl, Ul)
    der = {"envelope": derivative_stats(full, Xe, Ue, acc_e, xdot_e),
           "log": derivative_stats(full, Xl, Ul, acc_l, xdot_l)}
    der["envelope"]["seed"] = seed
    timings["derivatives_s"] = time.perf_counter() - t0

    # part 2
    t0 = time.perf_counter()
    Xp = plant_predictions(plant, log, starts, n_steps)
    Xm = model_predictions(full, log, starts, n_steps, settings.substeps,
                           settings.engine_lag_s)
    X_log = np.stack([log["x"][i:i + n_steps + 1] for i in starts])
    pred = prediction_stats(Xm, Xp)
    typ = _x_typ_user()
    look_s = (np.arange(n_steps + 1) * log["dt_s"]).tolist()
    pred.update({
        "lookahead_s": look_s, "n_starts": int(starts.size),
        "start_t_s": log["t_s"][starts].tolist(), "dt_s": log["dt_s"],
        "substeps": settings.substeps, "horizon_s": look_s[-1],
        "engine_lag_s": settings.engine_lag_s,
        "plant_vs_log": prediction_stats(Xp, X_log), "x_typ": typ,
        "method": ("From each start row the logged controls of the next hp rows are "
                   "held, each for its dT, and fed to the controller's RK4 rollout "
                   "(its default model: with the engine-lag state, observed from the "
                   "logged throttle) "
                   "and to JSBSim put at the logged state by JSBSimPlant.set_state; "
                   "errors are model minus JSBSim. plant_vs_log is JSBSim "
                   "re-initialized against the flown log itself: what the "
                   "re-initialization leaves unmatched.")})
    pred["score"] = prediction_score(pred, typ)
    at_h = {k: {"rms": pred["rms"][k][-1], "max": pred["max"][k][-1],
                "rms_over_typ": pred["rms"][k][-1] / typ[k]} for k in STATE_KEYS}
    worst = max(at_h, key=lambda k: at_h[k]["rms_over_typ"])
    pred["at_horizon"] = at_h
    pred["worst_at_horizon"] = {"state": worst, **at_h[worst]}
    timings["prediction_s"] = time.perf_counter() - t0

    # parts 4 and 3 trim a plant of their own, one that has never been through
    # set_state (JSBSimPlant.reset once kept the sideslip set_state wrote, and
    # FGLinearization then did not return; reset now clears it, tests/test_plant.py)
    plant = JSBSimPlant(run_dir=out_dir / ".jsbsim-trim")
    freeze_fuel(plant)
    t0 = time.perf_counter()
    jsb = {vt: jsbsim_modes(plant, vt) for vt in MODE_TRIMS_MPS}
    modes_out = []
    for vt in MODE_TRIMS_MPS:
        cmp_ = mode_comparison(model_modes_at(full, vt), jsb[vt])
        modes_out.append({"vt_mps": vt, "h_m": TRIM_H_M,
                          "jsbsim_eigenvalues": [_c(z) for z in jsb[vt]["eigenvalues"]],
                          **cmp_})
    timings["modes_s"] = time.perf_counter() - t0

    # part 3
    t0 = time.perf_counter()
    resp = responses(full, plant)
    timings["responses_s"] = time.perf_counter() - t0

    # part 5
    t0 = time.perf_counter()
    base = {"derivatives": derivative_guard(der["envelope"])["score"],
            "derivatives_log": derivative_guard(der["log"])["score"],
            "prediction": pred["score"],
            "modes": max(m["score"] for m in modes_out)}
    simp = {}
    for name, m in ablated.items():
        d_env = derivative_stats(m, Xe, Ue, acc_e)
        d_log = derivative_stats(m, Xl, Ul, acc_l)
        p = prediction_stats(model_predictions(m, log, starts, n_steps, settings.substeps,
                                               settings.engine_lag_s), Xp)
        md = [{"vt_mps": vt, **mode_comparison(model_modes_at(m, vt), jsb[vt])}
              for vt in MODE_TRIMS_MPS]
        score = {"derivatives": derivative_guard(d_env)["score"],
                 "derivatives_log": derivative_guard(d_log)["score"],
                 "prediction": prediction_score(p, typ),
                 "modes": max(x["score"] for x in md)}
        simp[name] = {
            "derivatives_envelope": d_env["accelerations"],
            "derivatives_log": d_log["accelerations"],
            "prediction_rms_at_horizon": {k: p["rms"][k][-1] for k in STATE_KEYS},
            "modes": md, "score": score,
            "cost": {k: score[k] - base[k] for k in base}}
    if settings.engine_lag_s > 0:
        # The controller's engine-lag state (not a ModelOptions switch): at a settled
        # engine it changes neither the derivatives nor the modes, only the prediction.
        p = prediction_stats(model_predictions(full, log, starts, n_steps,
                                               settings.substeps), Xp)
        score = dict(base, prediction=prediction_score(p, typ))
        simp["engine_lag"] = {
            "prediction_rms_at_horizon": {k: p["rms"][k][-1] for k in STATE_KEYS},
            "score": score, "cost": {k: score[k] - base[k] for k in base},
            "note": "the controller's 13th state (MPCSettings.engine_lag_s); off = the "
                    "paper's 12-state model; derivatives and modes are at a settled "
                    "engine, where it changes nothing"}
    costliest = {part: max(simp, key=lambda n, part=part: simp[n]["cost"][part])
                 for part in base}
    timings["simplifications_s"] = time.perf_counter() - t0

    guards = {"derivatives_envelope": derivative_guard(der["envelope"]),
              "derivatives_log": derivative_guard(der["log"]),
              "modes": {f"{m['vt_mps']:g}_mps_{name}": m[name]["ok"]
                        for m in modes_out for name in NAMED_MODES}}
    guards_ok = (all(v["ok"] for k, v in guards["derivatives_envelope"].items() if k != "score")
                 and all(v["ok"] for k, v in guards["derivatives_log"].items() if k != "score")
                 and all(guards["modes"].values()))
    summary = {
        "log": {"dir": log["dir"], "flown_by_compare": flown, "rows": int(len(log["t_s"])),
                "dt_s": log["dt_s"]},
        "plant_initialization": PLANT_INIT_NOTE,
        "derivatives": der, "prediction": pred, "responses": resp,
        "modes": modes_out,
        "simplifications": {"base_score": base, "options": simp, "costliest": costliest,
                            "score_definitions": {
                                "derivatives": "largest (median or p95) / guard limit over "
                                               "the 6 accelerations, envelope states",
                                "derivatives_log": "the same at the log's states",
                                "prediction": "RMS over the 12 states of (RMS error at "
                                              "10 s look-ahead / MPCSettings.x_typ)",
                                "modes": "largest mode error / guard limit over the trims",
                                "cost": "score with the effect off minus the full model's"}},
        "guards": guards, "guards_ok": bool(guards_ok),
        "timings_s": timings,
    }
    if plots:
        from autopilot.compare.plots import plot_all

        summary["plots"] = [p.name for p in plot_all(summary, out_dir / "plots")]
    summary["wall_s"] = time.perf_counter() - t_wall0
    write_json_atomic(out_dir / "summary.json", summary)
    return summary


# ---------------------------------------------------------------------------------
# table
# ---------------------------------------------------------------------------------

def _fmt_mode(z) -> str:
    if z is None:
        return "-"
    re_, im = z
    return f"{re_:.3f}" if abs(im) < 1e-9 else f"{re_:.3f}{im:+.3f}j"


def format_table(summary: dict) -> str:
    """The printed table of a comparison summary (all five parts)."""
    lines = []
    der = summary["derivatives"]
    lines.append("1. derivative mismatch |model - JSBSim| (median / p95 / max; guard "
                 "median / p95)")
    lines.append(f"   {'component':<13}{'envelope n=' + str(der['envelope']['n']):>28}"
                 f"{'log n=' + str(der['log']['n']):>28}{'guard':>14}")
    for k in ACCEL_KEYS:
        e, g = der["envelope"]["accelerations"][k], der["log"]["accelerations"][k]
        lines.append(f"   {k:<13}{e['median']:>9.4f}{e['p95']:>9.4f}{e['max']:>10.4f}"
                     f"{g['median']:>9.4f}{g['p95']:>9.4f}{g['max']:>10.4f}"
                     f"{MEDIAN_LIMIT[k]:>7g}/{P95_LIMIT[k]:g}")
    pred = summary["prediction"]
    look = pred["lookahead_s"]
    cols = [k for k in (2, 5, 10) if any(abs(t - k) < 1e-6 for t in look)]
    idx = [min(range(len(look)), key=lambda i, c=c: abs(look[i] - c)) for c in cols]
    lines.append("")
    lines.append(f"2. prediction mismatch over the horizon, {pred['n_starts']} starts "
                 "(RMS at look-ahead; max and JSBSim-vs-log RMS at "
                 f"{look[-1]:g} s)")
    lines.append("   " + f"{'state':<11}" + "".join(f"{'rms ' + f'{c:g}' + ' s':>11}"
                                                      for c in cols)
                 + f"{'max':>11}{'vs log':>11}{'rms/typ':>9}")
    for k in STATE_KEYS:
        lines.append("   " + f"{k:<11}" + "".join(f"{pred['rms'][k][i]:>11.3f}" for i in idx)
                     + f"{pred['max'][k][-1]:>11.3f}{pred['plant_vs_log']['rms'][k][-1]:>11.3f}"
                     + f"{pred['at_horizon'][k]['rms_over_typ']:>9.2f}")
    w = pred["worst_at_horizon"]
    lines.append(f"   worst at {look[-1]:g} s (relative to x_typ): {w['state']} RMS "
                 f"{w['rms']:.3f}, max {w['max']:.3f} ({w['rms_over_typ']:.2f} x typical)")
    lines.append("")
    lines.append("3. step / doublet responses from trim: RMS(model - JSBSim) of the "
                 "deviation from trim")
    for name, _, _ in RESPONSE_INPUTS:
        r = summary["responses"][name]
        parts = []
        for kind in ("step", "doublet"):
            parts.append(kind + " " + ", ".join(
                f"{s} {r[kind]['rms_diff'][STATE_KEY_OF[s]]:.3f}" for s in RESPONSE_STATES[name]))
        lines.append(f"   {name:<5}" + "; ".join(parts))
    lines.append("")
    lines.append("4. modes: model vs JSBSim FGLinearization (8 states without Rpm0, Psi, "
                 "Lat, Lon, Alt)")
    lines.append(f"   {'vt':>4} {'mode':<13}{'model':>18}{'JSBSim':>18}{'error':>9}  ok")
    for m in summary["modes"]:
        for name in NAMED_MODES:
            row = m[name]
            err = row.get("rel_err_magnitude", row.get("abs_err_per_s"))
            unit = "" if name == "spiral" else "%"
            val = "-" if err is None else (f"{err:.4f}" if name == "spiral"
                                           else f"{100 * err:.1f}{unit}")
            lines.append(f"   {m['vt_mps']:>4g} {name:<13}{_fmt_mode(row['model']):>18}"
                         f"{_fmt_mode(row['jsbsim']):>18}{val:>9}  "
                         f"{'yes' if row['ok'] else 'NO'}")
    lines.append("")
    simp = summary["simplifications"]
    lines.append("5. simplifications: score with the effect off (full model first; cost = "
                 "increase)")
    parts = ("derivatives", "derivatives_log", "prediction", "modes")
    lines.append(f"   {'option off':<17}" + "".join(f"{p:>20}" for p in parts))
    lines.append(f"   {'(full model)':<17}" + "".join(f"{simp['base_score'][p]:>10.3f}{'':10}"
                                                     for p in parts))
    for name, s in simp["options"].items():
        lines.append(f"   {name:<17}" + "".join(
            f"{s['score'][p]:>10.3f} ({s['cost'][p]:+7.2f})" for p in parts))
    lines.append("   costliest: " + ", ".join(f"{p} {n}" for p, n in simp["costliest"].items()))
    lines.append("")
    lines.append("guards (model issue): " + ("all pass" if summary["guards_ok"] else "FAIL"))
    return "\n".join(lines)


__all__ = ["ACCEL_KEYS", "PLANT_INIT_NOTE", "XDOT_KEYS", "derivative_guard",
           "derivative_stats", "format_table", "jsbsim_modes", "load_log",
           "mode_comparison", "plant_derivatives", "run_compare", "sample_states",
           "switchable_options"]
