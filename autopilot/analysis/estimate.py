"""The estimate in the flight log: the estimation error, the steady error.

``flight.csv`` keeps the true state in its state columns (``vt_mps`` ... ``h_m``) and
adds, after the set points (:data:`autopilot.record.columns.ESTIMATE_COLUMNS`):

* ``est_`` + every state column: the estimate the sequencer and the controller got
  (with ``sensors: ideal`` the measurement: the truth, or a failed sensor's reading);
* ``wind_n_mps``, ``wind_e_mps``, ``wind_d_mps``: the true wind (steady plus
  turbulence, toward which the air moves) and ``est_wind_*``: the estimate's;
* ``dist_*``: the offset-free controller's disturbances the step planned with
  (:data:`autopilot.estimation.disturbance.DISTURBANCE_COLUMNS`; empty without).

``summary.json`` gets ``estimation`` (:func:`estimation_summary`: RMS and largest
estimate-minus-truth per state and for the wind) and, per leg and held state,
``steady_error`` (:func:`steady_errors`: the error of the truth against the set point
from ``STEADY_AFTER_S`` after the leg's start, the floors' window).
"""

from __future__ import annotations

import numpy as np

from autopilot.core.states import STATE_NAMES, wrap_180
from autopilot.mission import STATE_KEY_OF, setpoint_column
from autopilot.record.columns import (
    EST_STATE_COLUMNS,
    EST_WIND_COLUMNS,
    STATE_COLUMNS,
    WIND_COLUMNS,
)

#: a leg's steady error is judged from this long after its start (the floors)
STEADY_AFTER_S = 60.0


def _errors(data: dict, col: str) -> np.ndarray:
    """Estimate minus truth of one column (heading wrapped to +-180 deg), finite rows."""
    e = data[f"est_{col}"] - data[col]
    if col == "psi_deg":
        e = wrap_180(e)
    return e[np.isfinite(e)]


def estimation_summary(data: dict) -> dict | None:
    """The estimation error over the whole flight, from the log's columns.

    Returns
    -------
    dict or None
        ``rms`` and ``max_abs``: state column -> figure (user units), and ``wind``
        (``rms_mps`` and ``max_mps`` of the horizontal wind error's magnitude);
        None for a log without the estimate's columns.
    """
    if not all(c in data for c in EST_STATE_COLUMNS) or data["t_s"].size == 0:
        return None
    rms, mx = {}, {}
    for col in STATE_COLUMNS:
        e = _errors(data, col)
        rms[col] = float(np.sqrt(np.mean(e * e))) if e.size else None
        mx[col] = float(np.max(np.abs(e))) if e.size else None
    out = {"rms": rms, "max_abs": mx}
    if all(c in data for c in WIND_COLUMNS + EST_WIND_COLUMNS):
        en = data["est_wind_n_mps"] - data["wind_n_mps"]
        ee = data["est_wind_e_mps"] - data["wind_e_mps"]
        mag = np.hypot(en, ee)
        mag = mag[np.isfinite(mag)]
        out["wind"] = {"rms_mps": float(np.sqrt(np.mean(mag * mag))) if mag.size else None,
                       "max_mps": float(np.max(mag)) if mag.size else None}
    return out


def steady_errors(leg: dict, data: dict) -> dict:
    """Each held state's error from ``STEADY_AFTER_S`` after the leg's start.

    Parameters
    ----------
    leg : dict
        The leg's summary entry (``index``, ``t_start_s``, ``states``).
    data : dict
        The log's columns.

    Returns
    -------
    dict
        State column -> {``from_s``, ``mean``, ``max_abs``} of the truth minus the set
        point flown (heading wrapped); None where the leg has no row that late.
    """
    out = {}
    t = data["t_s"]
    t0 = float(leg["t_start_s"]) + STEADY_AFTER_S
    rows = (data["leg"] == leg["index"]) & (t >= t0 - 1e-9)
    for col in leg.get("states") or {}:
        n = next(m for m in STATE_NAMES if STATE_KEY_OF[m] == col)
        sp = data.get(setpoint_column(n))
        sel = rows & np.isfinite(sp) if sp is not None else rows & False
        if not np.any(sel):
            out[col] = None
            continue
        e = data[col][sel] - sp[sel]
        if n == "psi":
            e = wrap_180(e)
        out[col] = {"from_s": t0, "mean": float(np.mean(e)),
                    "max_abs": float(np.max(np.abs(e)))}
    return out
