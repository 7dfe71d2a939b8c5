"""The flight log: ``flight.csv`` written row by row, ``summary.json`` and its metrics.

The CSV is flushed after every row and the summary is rewritten (atomically) at the
start, at every leg switch and at the end, so a crash or Ctrl-C leaves a valid CSV up
to that moment and a summary marked incomplete.

Columns (units in the names; angles in degrees, psi in [0, 360))::

    t_s, leg, vt_mps, alpha_deg, beta_deg, phi_deg, theta_deg, psi_deg, p_dps, q_dps,
    r_dps, xN_m, yE_m, h_m, thtl, de_deg, da_deg, dr_deg, mpc_ms, mpc_iters, qp_status,
    fallback, fault, sensor, <state>_sp_<unit> for every state any leg holds

A row holds the plant's true state at ``t_s`` and the controls applied from ``t_s``
on (a jammed input at its jammed value); ``mpc_ms`` is the wall time of that whole
controller step (all iterations); ``fault`` names the faults active in the plant or
the solver (``engine;jam:da_deg=3;sensor:vt_mps=nan``, empty when none) and
``sensor`` the states the controller's estimator did not take as measured
(``vt:nan``; :mod:`autopilot.flight.faults`).
"""

from __future__ import annotations

import csv
import json
import math
import os
from dataclasses import asdict
from pathlib import Path

import numpy as np

from autopilot.errors import AutopilotError
from autopilot.mission import (
    STATE_KEY_OF,
    LegRecord,
    Mission,
    make_target,
    setpoint_column,
)
from autopilot.states import INPUT_NAMES, STATE_NAMES, to_user_units, wrap_pi

STATE_COLUMNS = tuple(STATE_KEY_OF[n] for n in STATE_NAMES)
INPUT_COLUMNS = ("thtl", "de_deg", "da_deg", "dr_deg")
BASE_COLUMNS = ("t_s", "leg") + STATE_COLUMNS + INPUT_COLUMNS + (
    "mpc_ms", "mpc_iters", "qp_status", "fallback")
#: the fault columns, after the base columns (a log written before them has none)
FAULT_COLUMNS = ("fault", "sensor")
#: columns that hold text, not numbers
TEXT_COLUMNS = ("qp_status",) + FAULT_COLUMNS

#: rows used for the steady-state error: the leg's last 20 s (missions issue)
STEADY_WINDOW_S = 20.0
#: a held state counts as stepped (and gets an overshoot) when its initial error
#: exceeds this fraction of its typical deviation
STEP_FRACTION_OF_TYPICAL = 0.1
#: states whose peak magnitude every leg reports, held or not (issue 19): the
#: envelope a pilot watches whatever the leg asks
PEAK_COLUMNS = ("beta_deg", "phi_deg", "alpha_deg")
#: slack on bound checks, in the bound's units (floating-point round-off)
BOUND_SLACK = 1e-6
#: a soft state bound counts as violated past this fraction of the typical deviation
SOFT_BOUND_FRACTION = 0.1


def setpoint_columns(mission: Mission) -> tuple[str, ...]:
    """The set-point columns of a mission's log, in state order."""
    held = set()
    for leg in mission.legs:
        held.update(leg.held_states)
    return tuple(setpoint_column(n) for n in STATE_NAMES if n in held)


def _json_safe(obj):
    """Arrays to lists and non-finite floats to None, recursively (strict JSON)."""
    if isinstance(obj, dict):
        return {str(k): _json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_json_safe(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _json_safe(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return v if math.isfinite(v) else None
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj


def write_json_atomic(path: Path, data) -> None:
    """Write JSON to ``path`` through a temporary file and a rename."""
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(_json_safe(data), indent=2, allow_nan=False) + "\n")
    os.replace(tmp, path)


class FlightLog:
    """Writes one flight's ``flight.csv`` and ``summary.json`` into ``out_dir``.

    Parameters
    ----------
    out_dir : str or Path
        Run directory (created).
    mission : Mission
    extra : dict, optional
        Anything else for the summary's top level (command line, versions, ...).
    """

    def __init__(self, out_dir, mission: Mission, extra: dict | None = None):
        self.dir = Path(out_dir)
        self.dir.mkdir(parents=True, exist_ok=True)
        self.mission = mission
        self.csv_path = self.dir / "flight.csv"
        self.summary_path = self.dir / "summary.json"
        self.sp_columns = setpoint_columns(mission)
        self.columns = BASE_COLUMNS + FAULT_COLUMNS + self.sp_columns
        self._file = open(self.csv_path, "w", newline="", encoding="utf-8")  # noqa: SIM115
        self._writer = csv.writer(self._file)
        self._writer.writerow(self.columns)
        self._file.flush()
        self.rows: list[list] = []
        self.extra = dict(extra or {})
        self.status = "running"
        self.write_summary([], status="running")

    def record(self, t_s: float, leg_index: int, x, u, diag, mpc_ms: float,
               x_sp_user: dict, fault: str = "", sensor: str = "") -> None:
        """Append one control step's row and flush it to disk.

        Parameters
        ----------
        t_s : float
            Mission time of the state.
        leg_index : int
        x : (12,) array
            Plant state at ``t_s`` (SI, radians).
        u : (4,) array
            Controls applied from ``t_s`` on.
        diag : StepDiagnostics
        mpc_ms : float
            Wall time of the whole controller step.
        x_sp_user : dict
            Set-point column -> value in user units, for the leg's held states.
        fault : str
            The active faults (``FaultSchedule.label``); empty when none.
        sensor : str
            The estimator's flags of this step (``FaultSchedule.observe``).
        """
        xs = [float(to_user_units(n, x[i])) for i, n in enumerate(STATE_NAMES)]
        i_psi = STATE_NAMES.index("psi")
        xs[i_psi] %= 360.0
        if round(xs[i_psi], 9) >= 360.0:  # 359.9999999999 must not print as 360.0
            xs[i_psi] = 0.0
        row = [round(float(t_s), 6), int(leg_index)] + xs + [float(v) for v in u] + [
            float(mpc_ms), int(diag.iterations), str(diag.qp_status), int(bool(diag.fallback)),
            str(fault), str(sensor)]
        row += [x_sp_user.get(c, "") for c in self.sp_columns]
        self._writer.writerow([_cell(v) for v in row])
        self._file.flush()
        self.rows.append(row)

    def close(self) -> None:
        """Close the CSV file."""
        if not self._file.closed:
            self._file.close()

    def write_summary(self, records: list[LegRecord], status: str, reason: str = "",
                      extra: dict | None = None) -> dict:
        """Rewrite ``summary.json`` with per-leg metrics from the rows so far.

        Parameters
        ----------
        records : list of LegRecord
            The sequencer's leg records.
        status : str
            ``"running"``, ``"complete"``, ``"plant_health"``, ``"interrupted"`` or
            ``"error"``.
        reason : str
            Why the flight ended, when not complete.
        extra : dict, optional
            Added to the summary's top level.

        Returns
        -------
        dict
            The summary as written.
        """
        self.status = status
        self.extra.update(extra or {})
        data = columns_from_rows(self.columns, self.rows)
        summary = build_summary(self.mission, records, data, status, reason, self.extra)
        write_json_atomic(self.summary_path, summary)
        return summary


def _cell(v):
    if isinstance(v, float):
        return "nan" if not math.isfinite(v) else repr(round(v, 9))
    return v


def columns_from_rows(columns, rows) -> dict:
    """Column name -> numpy array (strings for ``TEXT_COLUMNS``)."""
    out = {}
    for j, name in enumerate(columns):
        vals = [r[j] for r in rows]
        if name in TEXT_COLUMNS:
            out[name] = np.array(vals, dtype=object)
        else:
            out[name] = np.array([np.nan if v == "" else float(v) for v in vals], dtype=float)
    return out


def read_log(path) -> dict:
    """Read a ``flight.csv`` back into column arrays (see :func:`columns_from_rows`).

    A last line cut off mid-write (a killed process) is dropped.
    """
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = [r for r in reader if len(r) == len(header)]
    return columns_from_rows(header, rows)


def check_out_dir(out: Path, holds=("flight.csv", "summary.json"), what="a flight") -> None:
    """Refuse an output directory that would overwrite results, or cannot be made.

    Creates the directory (and its parents) so an unwritable place is a one-line
    error before anything flies.
    """
    if out.exists() and not out.is_dir():
        raise AutopilotError(f"--out {out}: exists and is not a directory; allowed: a new "
                             "or empty directory")
    if out.is_dir() and any((out / name).exists() for name in holds):
        raise AutopilotError(f"--out {out}: already holds {what} ({holds[0]}); allowed: a "
                             "new or empty directory, so no earlier run is overwritten")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise AutopilotError(f"--out {out}: cannot create it ({exc.strerror or exc}); "
                             "allowed: a directory that can be written") from None


def read_run_log(run_dir, label: str = "") -> dict:
    """Read ``flight.csv`` of a run directory, or raise one line saying what is wrong.

    Parameters
    ----------
    run_dir : str or Path
        A directory written by ``autopilot fly``.
    label : str
        Prefix naming where the path came from in messages (e.g. ``"--log "``).

    Returns
    -------
    dict
        The log's columns (:func:`read_log`), with at least one row.

    Raises
    ------
    AutopilotError
        If the directory or its flight.csv is missing, unreadable or empty.
    """
    run_dir = Path(run_dir)
    csv_path = run_dir / "flight.csv"
    allowed = "allowed: a run directory written by 'autopilot fly'"
    if not run_dir.is_dir():
        raise AutopilotError(f"{label}{run_dir}: no such run directory; {allowed}")
    if not csv_path.is_file():
        raise AutopilotError(f"{label}{run_dir}: has no flight.csv; {allowed}")
    try:
        data = read_log(csv_path)
    except (StopIteration, ValueError, KeyError, UnicodeDecodeError) as exc:
        raise AutopilotError(f"{label}{csv_path}: not a flight log ({type(exc).__name__}); "
                             "allowed: a flight.csv written by 'autopilot fly'") from None
    if "t_s" not in data or data["t_s"].size == 0:
        raise AutopilotError(f"{label}{csv_path}: has no rows; allowed: a flight log with "
                             "at least one control step")
    return data


# ---------------------------------------------------------------------------------
# Metrics
# ---------------------------------------------------------------------------------

def _state_error(name: str, values_user, sp_user):
    """State minus set point in user units; for psi a continuous series.

    The heading error is wrapped to (-180, 180] and then unwrapped along the leg
    (shifted by a whole turn so that its last sample keeps the wrapped value): a
    change that starts at exactly 180 deg would otherwise jump from +180 to -179
    on the first sample and count as an overshoot of ~180 deg.
    """
    err = np.asarray(values_user, dtype=float) - np.asarray(sp_user, dtype=float)
    if name == "psi" and err.size:
        wrapped = np.degrees(wrap_pi(np.radians(err)))
        err = np.degrees(np.unwrap(np.radians(wrapped)))
        err += wrapped[-1] - err[-1]
    return err


def settled_from(t, err, tol) -> float:
    """The earliest time after which |err| <= tol holds to the end of the series.

    Parameters
    ----------
    t, err : arrays
        Times and the error at each (the same length).
    tol : float

    Returns
    -------
    float
        ``t[0]`` if it never leaves the band, inf if it never settles.
    """
    outside = np.flatnonzero(np.abs(err) > tol)
    if outside.size == 0:
        return float(t[0])
    k = outside[-1] + 1
    return float(t[k]) if k < len(t) else math.inf


def overshoot(err) -> float | None:
    """How far past the set point the state went after first crossing it.

    Parameters
    ----------
    err : array
        State minus set point over the leg (heading wrapped).

    Returns
    -------
    float or None
        0 if it never crossed; None for an empty series.
    """
    err = np.asarray(err, dtype=float)
    if err.size == 0:
        return None
    s0 = np.sign(err[0])
    if s0 == 0:
        s0 = np.sign(err[np.nonzero(err)[0][0]]) if np.any(err) else 1.0
    crossed = np.nonzero(np.sign(err) != s0)[0]
    if crossed.size == 0:
        return 0.0
    past = -s0 * err[crossed[0]:]
    return float(max(0.0, np.max(past)))


def leg_metrics(mission: Mission, rec: LegRecord, data: dict, u_start=None) -> dict:
    """Metrics of one leg from the log columns (user units).

    Parameters
    ----------
    mission : Mission
    rec : LegRecord
    data : dict
        Log columns (:func:`columns_from_rows`).
    u_start : (4,) array, optional
        Controls before the first row (the trim); the first row's du is taken from
        them, so the first step's rate counts too.

    Returns
    -------
    dict
        duration, settled and when, and per held state: overshoot, maximum absolute
        deviation, steady-state error (mean over the last 20 s); ``peaks``: the largest
        |beta|, |phi|, |alpha| whether held or not; control effort (sum of |du| per
        input), bound violations, fallbacks, MPC step time statistics.
    """
    leg = mission.legs[rec.index]
    settings = mission.settings
    t = data.get("t_s", np.zeros(0))
    sel = data["leg"] == rec.index if t.size else np.zeros(0, dtype=bool)
    idx = np.nonzero(sel)[0]
    out = {"index": rec.index, "name": rec.name, "t_start_s": rec.t_start_s,
           "t_end_s": rec.t_end_s, "ended_by": rec.ended_by or "running",
           "duration_s": (None if rec.t_end_s is None else rec.t_end_s - rec.t_start_s),
           "settled": rec.settled, "settled_at_s": rec.settled_at_s, "steps": int(idx.size),
           "setpoints": rec.x_sp}
    if leg.end.settled is not None:
        out["settled_condition"] = {
            "tolerances": {STATE_KEY_OF[n]: float(to_user_units(n, v))
                           for n, v in leg.end.settled.tolerances.items()},
            "for_s": leg.end.settled.for_s}
    if idx.size == 0:
        return out
    tl = t[idx]
    states = {}
    typ = dict(zip(STATE_NAMES, settings.x_typ, strict=True))
    typ.update(leg.typical)
    for n in leg.held_states:
        col, spcol = STATE_KEY_OF[n], setpoint_column(n)
        err = _state_error(n, data[col][idx], data[spcol][idx])
        last = tl >= tl[-1] - STEADY_WINDOW_S + 1e-9
        stepped = abs(err[0]) > STEP_FRACTION_OF_TYPICAL * float(to_user_units(n, typ[n]))
        states[col] = {
            "setpoint": float(data[spcol][idx][0]),
            "initial_error": float(err[0]),
            "overshoot": overshoot(err) if stepped else None,
            "max_abs_dev": float(np.max(np.abs(err))),
            "steady_state_error": float(np.mean(err[last])),
        }
    out["states"] = states
    out["peaks"] = {col: float(np.max(np.abs(data[col][idx]))) for col in PEAK_COLUMNS}

    # controls: effort, bounds and rates (the first du is from the previous row)
    u = np.column_stack([data[c] for c in INPUT_COLUMNS])
    first = idx[0]
    if first > 0:
        u_prev = u[first - 1]
    else:
        u_prev = u[first] if u_start is None else np.asarray(u_start, dtype=float)
    du = np.diff(np.vstack([u_prev, u[idx]]), axis=0)
    dt = settings.dt_s
    tgt = make_target(  # the leg's bounds in force
        leg, np.zeros(len(STATE_NAMES)), settings)
    u_min = tgt.u_min if tgt.u_min is not None else settings.u_min
    u_max = tgt.u_max if tgt.u_max is not None else settings.u_max
    ud_min = tgt.udot_min if tgt.udot_min is not None else settings.udot_min
    ud_max = tgt.udot_max if tgt.udot_max is not None else settings.udot_max
    x_min = tgt.x_min if tgt.x_min is not None else settings.x_min
    x_max = tgt.x_max if tgt.x_max is not None else settings.x_max
    ub = u[idx]
    rate = du / dt
    viol = {}
    for j, col in enumerate(INPUT_COLUMNS):
        viol[col] = int(np.sum((ub[:, j] < u_min[j] - BOUND_SLACK)
                               | (ub[:, j] > u_max[j] + BOUND_SLACK)))
        viol[col + "_rate"] = int(np.sum((rate[:, j] < ud_min[j] - BOUND_SLACK)
                                         | (rate[:, j] > ud_max[j] + BOUND_SLACK)))
    # state bounds are soft (SPEC sec. 3, with slacks): a row counts past its bound by
    # more than a tenth of the state's typical deviation (e.g. 0.5 deg of bank), not
    # the slack's few hundredths that hold a bank limit at 25.0x deg
    x_typ = settings.x_typ if tgt.x_typ is None else tgt.x_typ
    for i, n in enumerate(STATE_NAMES):
        if math.isfinite(x_min[i]) or math.isfinite(x_max[i]):
            col = STATE_KEY_OF[n]
            lo, hi = float(to_user_units(n, x_min[i])), float(to_user_units(n, x_max[i]))
            past = float(to_user_units(n, SOFT_BOUND_FRACTION * x_typ[i]))
            v = data[col][idx]
            viol[col] = int(np.sum((v < lo - past) | (v > hi + past)))
    out["control_effort"] = {INPUT_COLUMNS[j]: float(np.sum(np.abs(du[:, j])))
                             for j in range(len(INPUT_NAMES))}
    out["max_abs_rate"] = {INPUT_COLUMNS[j]: float(np.max(np.abs(rate[:, j])))
                           for j in range(len(INPUT_NAMES))}
    out["bound_violations"] = viol
    out["bound_violations_total"] = int(sum(viol.values()))
    out["fallbacks"] = int(np.nansum(data["fallback"][idx]))
    ms = data["mpc_ms"][idx]
    it = data["mpc_iters"][idx]
    out["mpc_ms"] = {"median": float(np.median(ms)), "p95": float(np.percentile(ms, 95)),
                     "max": float(np.max(ms))}
    out["mpc_iters"] = {"mean": float(np.mean(it)), "max": int(np.max(it))}
    status = data["qp_status"][idx]
    out["qp_not_solved"] = int(sum(1 for s in status if s != "solved"))
    return out


def build_summary(mission: Mission, records, data: dict, status: str, reason: str = "",
                  extra: dict | None = None) -> dict:
    """The whole ``summary.json`` content."""
    settings = {k: getattr(mission.settings, k) for k in mission.settings.field_names()}
    t = data.get("t_s", np.zeros(0))
    ms = data.get("mpc_ms", np.zeros(0))
    summary = {
        "mission": mission.name,
        "mission_file": mission.path,
        "description": mission.description,
        "status": status,
        "complete": status == "complete",
        "reason": reason,
        "initial": asdict(mission.initial),
        "plant": asdict(mission.plant),
        "controller_overrides": mission.overrides,
        "settings": settings,
        "steps": int(t.size),
        "t_end_s": float(t[-1] + mission.settings.dt_s) if t.size else 0.0,
        "mpc_ms_total": float(np.sum(ms)) if ms.size else 0.0,
        "legs": [leg_metrics(mission, r, data, (extra or {}).get("trim_controls"))
                 for r in records],
    }
    glide = (extra or {}).get("glide")
    for leg in summary["legs"]:
        leg["target"] = _target_flown(leg, glide)
    summary["fallbacks"] = fallback_counts(data)
    summary.update(extra or {})
    return summary


def _target_flown(leg: dict, glide) -> str:
    """Which target a leg flew: ``leg``, ``glide`` or ``leg, then glide from T s``."""
    if not glide:
        return "leg"
    t0, t1, tg = leg["t_start_s"], leg["t_end_s"], glide["from_s"]
    if tg <= t0 + 1e-9:
        return "glide"
    if t1 is None or tg < t1 - 1e-9:
        return f"leg, then glide from {tg:g} s"
    return "leg"


def fallback_counts(data: dict) -> dict:
    """Fallback steps of the whole flight: ``total``, ``during_solver_faults`` (rows
    whose ``fault`` column names ``solver``) and ``outside_solver_faults``."""
    fb = np.nan_to_num(np.asarray(data.get("fallback", np.zeros(0)), dtype=float)) > 0
    faults = data.get("fault")
    solver = (np.array(["solver" in str(f).split(";") for f in faults], dtype=bool)
              if faults is not None and len(faults) == len(fb) else np.zeros(len(fb), bool))
    return {"total": int(np.sum(fb)), "during_solver_faults": int(np.sum(fb & solver)),
            "outside_solver_faults": int(np.sum(fb & ~solver))}
