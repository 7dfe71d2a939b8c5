"""An aircraft's maximum operating speed (Vmo/Mmo, Vno) and what it caps.

The derived envelope (:mod:`autopilot.model.envelope`) knows how fast the model can
fly level, not how fast the aircraft may fly.  This module gives every aircraft a
:class:`autopilot.core.bounds.SpeedLimit`:

* from the shipped table (``speed_limits.yaml`` beside this module: type certificate
  data sheets and flight manuals, each figure with its source), for a model of the
  ``jsbsim`` wheel listed there;
* else the derived default (:data:`DEFAULT_MMO_JET`; docs/aircraft.md, "Speed
  limits"): the calibrated airspeed of the model's largest level speed at its cruise
  altitude, and Mach 0.8 for a jet (no propeller);
* or the mission's own (``limits:``, :mod:`autopilot.mission.speedfile`).

:func:`with_speed_limit` caps the envelope's and the soft state bounds' top speed at
the fastest true airspeed the limit allows anywhere from 0 m to the ceiling (a set
point is then held to the limit at its own altitude by the mission checker).
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import yaml

from autopilot.core.bounds import AircraftLimits, SpeedLimit
from autopilot.model.airspeed import KT_MPS, cas_of, top_speed

#: the Mach limit of the derived default for a jet (docs/aircraft.md, "Speed limits")
DEFAULT_MMO_JET = 0.8
#: the altitude step the fastest allowed speed over the envelope is searched at, m
_H_STEP_M = 100.0
_TABLE_FILE = Path(__file__).with_name("speed_limits.yaml")
_TABLE: dict = {}


def table() -> dict:
    """The shipped table: aircraft name -> its entry (``name``, ``kcas``, ``mmo``,
    ``source``), read once."""
    if not _TABLE:
        _TABLE.update({str(k): v for k, v in yaml.safe_load(_TABLE_FILE.read_text()).items()})
    return _TABLE


def _is_jet(definition) -> bool:
    from autopilot.aircraft.propulsion.xml import read_propulsion

    spec = read_propulsion(definition.files.main, definition.files.engine_dir)
    return not any(e.thruster.kind == "propeller" for e in spec.engines)


def default_limit(lim: AircraftLimits, jet: bool) -> SpeedLimit:
    """The derived default of an aircraft the table does not list.

    Parameters
    ----------
    lim : AircraftLimits
        Its derived limits (the largest level speed and the cruise altitude).
    jet : bool
        No engine drives a propeller: the Mach limit :data:`DEFAULT_MMO_JET` applies.

    Returns
    -------
    SpeedLimit
    """
    h = float(lim.cruise[0])
    kcas = math.floor(cas_of(lim.vt_level_max_mps, h) / KT_MPS)
    mach = DEFAULT_MMO_JET if jet else math.inf
    why = (f"derived: the model's largest level speed {lim.vt_level_max_mps:.1f} m/s at "
           f"{h:g} m as calibrated airspeed" + (f", Mach {mach:g} for a jet" if jet else ""))
    return SpeedLimit(kcas=float(kcas), mmo=mach, name="Vmo", source=why, kind="derived")


def speed_limit_for(lim: AircraftLimits, definition) -> SpeedLimit:
    """The table's limit of a wheel aircraft it lists, else :func:`default_limit`.

    Parameters
    ----------
    lim : AircraftLimits
    definition : autopilot.aircraft.definition.Definition

    Returns
    -------
    SpeedLimit
    """
    entry = table().get(definition.name) if definition.files.in_wheel else None
    if entry is None:
        return default_limit(lim, _is_jet(definition))
    return SpeedLimit(kcas=float(entry["kcas"]), mmo=float(entry.get("mmo") or math.inf),
                      name=str(entry["name"]), source=str(entry["source"]), kind="table")


def fastest(speed: SpeedLimit, h_lo: float, h_hi: float) -> float:
    """The fastest true airspeed (m/s) the limit allows anywhere from h_lo to h_hi.

    Parameters
    ----------
    speed : SpeedLimit
    h_lo, h_hi : float
        Altitudes, m.

    Returns
    -------
    float
    """
    n = max(1, int(math.ceil((h_hi - h_lo) / _H_STEP_M)))
    return max(top_speed(speed.kcas, speed.mmo, h_lo + (h_hi - h_lo) * k / n)[0]
               for k in range(n + 1))


def with_speed_limit(lim: AircraftLimits, speed: SpeedLimit) -> AircraftLimits:
    """The limits with ``speed`` in force: the envelope's and the soft bounds' top
    true airspeed capped at the fastest the limit allows from 0 m to the ceiling.

    Parameters
    ----------
    lim : AircraftLimits
        The derived limits (or limits already capped: the caps before any speed
        limit are kept in ``notes`` and start again from there).
    speed : SpeedLimit

    Returns
    -------
    AircraftLimits
    """
    env_hi = lim.notes.get("vt_envelope_max", lim.envelope["vt"][1])
    bound_hi = lim.notes.get("vt_bound_max", lim.state_bounds["vt"][1])
    cap = math.floor(10.0 * fastest(speed, 0.0, lim.ceiling_m)) / 10.0
    envelope = {**lim.envelope, "vt": (lim.envelope["vt"][0], min(env_hi, cap))}
    bounds = {**lim.state_bounds, "vt": (lim.state_bounds["vt"][0], min(bound_hi, cap))}
    return dataclasses.replace(lim, envelope=envelope, state_bounds=bounds, speed=speed,
                               notes={**lim.notes, "vt_envelope_max": env_hi,
                                      "vt_bound_max": bound_hi})
