"""A mission's speed limits: ``limits: {vmo_kcas, mmo}`` and the set points held to them.

The controller holds a true airspeed; an aircraft may not fly faster than its
maximum operating speed, a calibrated airspeed (Vmo, Vno) and a Mach number (Mmo).
Which of them allows less depends on the altitude (below the crossover altitude the
airspeed, above it the Mach number), so each airspeed set point is converted at the
altitudes its leg flies (ISA, :mod:`autopilot.model.airspeed`) and compared with
both (docs/missions.md, "Speed limits").  The limit in force is the aircraft's
(:mod:`autopilot.model.speedlimits`: the shipped table, else the derived default)
or the mission's own ``limits:``, which may tighten a table's figures and replace a
derived default.  Every mistake is one line through the mission's checker.
"""

from __future__ import annotations

import math

from autopilot.core.bounds import SpeedLimit
from autopilot.core.yamldoc import Checker
from autopilot.core.yamldoc import fmt as _fmt
from autopilot.model.airspeed import KT_MPS, cas_of, mach, top_speed
from autopilot.model.speedlimits import with_speed_limit

#: the keys of ``limits:``
LIMIT_KEYS = ("vmo_kcas", "mmo")
#: what a mission may give where the aircraft's limit is the derived default (no
#: figure of the type is known, so the file's is taken): kt and Mach
_OPEN_KCAS, _OPEN_MMO = 1000.0, 3.0


def parse_limits(c: Checker, raw, lim):
    """``limits: {vmo_kcas: .., mmo: ..}`` (either or both): the aircraft's limits with
    the mission's speed limit in force.

    Parameters
    ----------
    c : Checker
    raw : object
        The ``limits:`` section as parsed.
    lim : autopilot.core.bounds.AircraftLimits
        The aircraft's (with its own speed limit).

    Returns
    -------
    autopilot.core.bounds.AircraftLimits
    """
    c.mapping(raw, "limits", (), LIMIT_KEYS)
    if not raw:
        c.fail("limits", "is empty; allowed: vmo_kcas and/or mmo")
    own = lim.speed
    table = own is not None and own.kind == "table"
    kcas, mmo = own.kcas, own.mmo
    if raw.get("vmo_kcas") is not None:
        kcas = _limit_value(c, raw["vmo_kcas"], "limits.vmo_kcas", "kt (calibrated)",
                            own.kcas if table else _OPEN_KCAS,
                            f"{own.name} ({own.source})" if table else "")
    if raw.get("mmo") is not None:
        fixed = table and math.isfinite(own.mmo)
        mmo = _limit_value(c, raw["mmo"], "limits.mmo", "", own.mmo if fixed else _OPEN_MMO,
                           f"Mmo ({own.source})" if fixed else "")
    given = ", ".join(f"{k} {_fmt(raw[k])}" for k in LIMIT_KEYS if raw.get(k) is not None)
    speed = SpeedLimit(kcas=kcas, mmo=mmo, name="Vmo" if own is None else own.name,
                       source=f"the mission's limits: {given}", kind="mission")
    return with_speed_limit(lim, speed)


def _limit_value(c: Checker, value, kp: str, unit: str, hi: float, whose: str) -> float:
    """A limit of ``limits:``: a number above 0, at most ``hi`` (the aircraft's own
    figure when ``whose`` names it: a mission may tighten a known limit, not pass it)."""
    v = c.number(value, kp, unit=unit)
    if not 0.0 < v <= hi:
        unit = f" {unit}" if unit else ""
        most = (f"at most {_fmt(hi)}{unit}, the aircraft's {whose}" if whose
                else f"at most {_fmt(hi)}{unit}")
        c.fail(kp, f"{_fmt(v)} is out of range; allowed: above 0, {most}")
    return v


def allowed(speed: SpeedLimit, h_lo: float, h_hi: float) -> tuple[float, float, str]:
    """The fastest true airspeed allowed all the way from h_lo to h_hi: (m/s, the
    altitude that sets it, ``"vmo"`` or ``"mmo"``).

    Under Vmo the allowed true airspeed grows with altitude and under Mmo it does not,
    so the least over the range is at one of its ends.

    Parameters
    ----------
    speed : SpeedLimit
    h_lo, h_hi : float
        Altitudes, m.

    Returns
    -------
    (float, float, str)
    """
    ends = [(*top_speed(speed.kcas, speed.mmo, h), h) for h in (h_lo, h_hi)]
    (v, which, h) = min(ends, key=lambda e: e[0])
    return v, h, which


def speed_message(lim, vt: float, h_lo: float, h_hi: float) -> str | None:
    """Why a true airspeed flown from h_lo to h_hi breaks the speed limit (None: it
    does not): ``380 m/s at 3000 m is 662 KCAS and Mach 1.16, above the A320's Vmo 350
    KCAS (source); allowed: up to 206.1 m/s at 3000 m``.

    Parameters
    ----------
    lim : autopilot.core.bounds.AircraftLimits
    vt : float
        True airspeed, m/s.
    h_lo, h_hi : float
        The altitudes flown at it, m.

    Returns
    -------
    str or None
    """
    speed = lim.speed
    if speed is None:
        return None
    top, h, which = allowed(speed, h_lo, h_hi)
    if vt <= top + 1e-9:
        return None
    at = f"{_fmt(h_lo)} m" if h_lo == h_hi else f"{_fmt(h_lo)}-{_fmt(h_hi)} m"
    limit = (f"{speed.name} {_fmt(speed.kcas)} KCAS" if which == "vmo"
             else f"Mmo {_fmt(speed.mmo)}")
    return (f"{_fmt(vt)} m/s at {_fmt(h)} m is {cas_of(vt, h) / KT_MPS:.0f} KCAS and Mach "
            f"{mach(vt, h):.2f}, above the {lim.aircraft}'s {limit} ({speed.source}); "
            f"allowed: up to {math.floor(10.0 * top) / 10.0:g} m/s at {at}")


def check_speeds(c: Checker, legs: list, initial, lim) -> None:
    """Every airspeed set point, and the initial airspeed, against the speed limit at
    the altitudes it is flown at (a leg's: from where the previous one left the
    altitude, the initial altitude for the first, to its own ``h_m`` set point); each
    leg's ``speed_cap_mps``, its soft airspeed bound, is set to what the limit allows
    over those altitudes.

    Parameters
    ----------
    c : Checker
    legs : list of autopilot.mission.legs.Leg
        Modified in place (``speed_cap_mps``).
    initial : autopilot.mission.legs.InitialCondition
    lim : autopilot.core.bounds.AircraftLimits
    """
    why = speed_message(lim, initial.vt_mps, initial.h_m, initial.h_m)
    if why:
        c.fail("initial.vt_mps", why)
    h = initial.h_m
    for i, leg in enumerate(legs):
        h_to = leg.setpoints.get("h", h)
        lo, hi = min(h, h_to), max(h, h_to)
        if "vt" in leg.setpoints:
            why = speed_message(lim, leg.setpoints["vt"], lo, hi)
            if why:
                c.fail(f"legs[{i}].setpoints.vt_mps", why)
        if lim.speed is not None:
            top = allowed(lim.speed, lo, hi)[0]
            if math.isfinite(top):
                leg.speed_cap_mps = math.floor(10.0 * top) / 10.0
        h = h_to
