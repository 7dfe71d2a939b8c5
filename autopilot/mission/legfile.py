"""The legs of a mission file: set points, Q and R weights, typical deviations, ends.

:func:`parse_leg` turns one entry of a mission's ``legs:`` list into a
:class:`autopilot.mission.legs.Leg` (format in ``docs/missions.md``): the set points
in SI units and checked against the aircraft's envelope and the bounds in force, the
states held by default or released with ``free``, the weights, and how the leg ends.
A route leg's own keys (``goto``, ``loiter``) are :mod:`autopilot.mission.routefile`'s.
Every mistake is one line through the mission's :class:`autopilot.core.yamldoc.Checker`,
like the rest of the file (:mod:`autopilot.mission.format`).
"""

from __future__ import annotations

import math
import re

import numpy as np

from autopilot.control.mpc.settings import DEFAULT_Q, MPCSettings
from autopilot.core.states import (
    INPUT_NAMES,
    INPUT_USER_UNIT,
    STATE_INDEX,
    STATE_NAMES,
    from_user_units,
    to_user_units,
    wrap_2pi,
)
from autopilot.core.yamldoc import Checker as _Checker
from autopilot.core.yamldoc import SignedNumber
from autopilot.core.yamldoc import fmt as _fmt
from autopilot.core.yamldoc import join as _join
from autopilot.core.yamldoc import kind as _kind
from autopilot.core.yamldoc import names as _names
from autopilot.core.yamldoc import show as _show
from autopilot.mission import routefile
from autopilot.mission.keys import INPUT_KEYS, RATE_KEYS, STATE_KEY_OF, STATE_KEYS
from autopilot.mission.keys import unit_word as _unit_word
from autopilot.mission.legs import (
    CARRIED,
    DEFAULT_HELD,
    FREE,
    WINGS_LEVEL,
    EndCondition,
    Leg,
    Loiter,
    SettledCondition,
)
from autopilot.mission.targets import apply_bounds

#: what an aircraft's ceiling is (``autopilot.model.envelope.ceiling``), for messages
CEILING_TEXT = "where its model's best climb at full throttle falls to 0.1 m/s"

_LEG_REQUIRED = ("name", "setpoints", "end")      # (a route leg needs only its name)
_LEG_OPTIONAL = ("q", "r", "typical", "bounds") + routefile.ROUTE_KEYS

_RELATIVE_HEADING = re.compile(r"^\s*([+-])\s*(\d+(?:\.\d*)?|\.\d+)\s*$")


def parse_bounds(c: _Checker, raw, keypath: str, lim):
    """Parse ``bounds: {inputs: .., rates: .., states: ..}`` (the mission's or a leg's)
    into vector units.

    Parameters
    ----------
    c : autopilot.core.yamldoc.Checker
        The mission file's checker.
    raw : object
        The ``bounds:`` section as parsed from YAML.
    keypath : str
        Its key path (``bounds`` or ``legs[i].bounds``).
    lim : autopilot.core.bounds.AircraftLimits
        The aircraft's limits: input bounds are intersected with its physical range.

    Returns
    -------
    u, udot, x : dict of str to (float, float)
        Input, input-rate and state name -> (min, max), in the state and input
        vectors' units.
    """
    c.mapping(raw, keypath, (), ("inputs", "rates", "states"))
    u, udot, xb = {}, {}, {}
    if raw.get("inputs") is not None:
        kp = f"{keypath}.inputs"
        c.mapping(raw["inputs"], kp, (), tuple(INPUT_KEYS))
        for key, v in raw["inputs"].items():
            n = INPUT_KEYS[key]
            i = INPUT_NAMES.index(n)
            unit = "deg" if INPUT_USER_UNIT[n] else ""
            lo, hi = c.pair(v, _join(kp, key), unit)
            # intersected with the aircraft's physical range, as autopilot.core.bounds does
            # for the paper's bounds (da -20..20 deg becomes -15..20 on the c172p)
            plo, phi_ = lim.physical_u_min[i], lim.physical_u_max[i]
            if hi < plo or lo > phi_:
                c.fail(_join(kp, key), f"[{_fmt(lo)}, {_fmt(hi)}] lies outside what the "
                       f"aircraft can do; allowed: overlapping [{plo:g}, {phi_:g}]"
                       + (f" {unit}" if unit else ""))
            u[n] = (max(lo, plo), min(hi, phi_))
    if raw.get("rates") is not None:
        kp = f"{keypath}.rates"
        c.mapping(raw["rates"], kp, (), tuple(RATE_KEYS))
        for key, v in raw["rates"].items():
            n = RATE_KEYS[key]
            unit = "deg/s" if INPUT_USER_UNIT[n] else "1/s"
            lo, hi = c.pair(v, _join(kp, key), unit)
            if lo > 0 or hi < 0:
                c.fail(_join(kp, key), f"[{_fmt(lo)}, {_fmt(hi)}] excludes 0; allowed: "
                       f"[min, max] with min <= 0 <= max in {unit}")
            udot[n] = (lo, hi)
    if raw.get("states") is not None:
        kp = f"{keypath}.states"
        c.mapping(raw["states"], kp, (), tuple(STATE_KEYS))
        for key, v in raw["states"].items():
            n = STATE_KEYS[key]
            lo, hi = c.pair(v, _join(kp, key), _unit_word(n))
            xb[n] = (float(from_user_units(n, lo)), float(from_user_units(n, hi)))
    return u, udot, xb


#: the states ``free`` may release: those a leg holds by default
_RELEASABLE = (*DEFAULT_HELD, *CARRIED, *WINGS_LEVEL)


def parse_leg(c: _Checker, raw, kp: str, settings: MPCSettings, lim,
              carried: dict | None = None) -> Leg:
    """Validate one leg of a mission file.

    Parameters
    ----------
    c : autopilot.core.yamldoc.Checker
        The mission file's checker (its mistakes are one line naming the file).
    raw : object
        The leg as parsed from YAML (a mapping, else a one-line error).
    kp : str
        Its key path, ``legs[i]``.
    settings : MPCSettings
        The mission's controller settings (the state bounds and default R in force).
    lim : autopilot.core.bounds.AircraftLimits
        The aircraft's limits: the set points are checked against its envelope.
    carried : dict, optional
        State name -> SI value the leg holds when it gives no set point of its own for
        a :data:`~autopilot.mission.legs.CARRIED` state (the last earlier set point, else
        the initial condition); None: none carried.

    Returns
    -------
    autopilot.mission.legs.Leg
    """
    route = _parse_leg_kind(c, raw, kp)
    name = c.string(raw["name"], f"{kp}.name")
    u_b, udot_b, x_b = ({}, {}, {})
    if raw.get("bounds") is not None:
        u_b, udot_b, x_b = parse_bounds(c, raw["bounds"], f"{kp}.bounds", lim)
    x_lo, x_hi = apply_bounds(settings.x_min, settings.x_max, x_b, STATE_NAMES)
    setpoints, psi_rel, released = _parse_setpoints(c, raw, kp, route, lim, (x_lo, x_hi))
    by_default = {**DEFAULT_HELD, **(carried or {})}
    if route is None and psi_rel is None and "psi" not in setpoints:
        by_default.update(WINGS_LEVEL)
    implied = tuple(n for n in by_default if n not in setpoints and n not in released)
    for n in implied:
        setpoints[n] = by_default[n]
    held = set(setpoints) | ({"psi"} if psi_rel is not None else set())
    q = _parse_q(c, raw, kp, held, route)
    r = _parse_r(c, raw, kp, settings)
    typical = _parse_typical(c, raw, kp)
    end = (_parse_end(c, raw["end"], f"{kp}.end", held, route) if "end" in raw
           else EndCondition())
    return Leg(name=name, setpoints=setpoints, psi_relative_rad=psi_rel, q=q, r=r,
               typical=typical, u_bounds=u_b, udot_bounds=udot_b, x_bounds=x_b, end=end,
               implied=implied, released=tuple(released), route=route)


def _parse_leg_kind(c: _Checker, raw, kp: str):
    """Check a leg's keys; its route (a goto or loiter leg) or None (a set-point leg,
    whose required keys must then all be there)."""
    c.mapping(raw, kp, _LEG_REQUIRED[:1], _LEG_REQUIRED[1:] + _LEG_OPTIONAL)
    route = routefile.parse_route(c, raw, kp)
    if route is None:
        for key in _LEG_REQUIRED[1:]:
            if key not in raw:
                c.fail(f"{kp}.{key}", "missing; this key is required")
    elif isinstance(route, Loiter) and "end" not in raw:
        c.fail(f"{kp}.end", "missing; a loiter leg needs end: with duration_s or turns "
               "(it circles until then)")
    return route


def _parse_setpoints(c: _Checker, raw, kp: str, route, lim, x_box):
    """A leg's set points (a route leg may give none: it holds its path, and beta by
    default): (state -> SI value, the relative heading in rad or None, the states
    released with ``free``)."""
    sp_raw = c.mapping(raw.get("setpoints", {}) if route is not None else raw["setpoints"],
                       f"{kp}.setpoints", (), tuple(STATE_KEYS))
    if route is not None:
        routefile.check_setpoints(c, sp_raw, kp, STATE_KEYS)
    elif not sp_raw:
        c.fail(f"{kp}.setpoints", "is empty; allowed: at least one state set point, "
               f"keys {_names(STATE_KEYS)}")
    setpoints, psi_rel, released = {}, None, []
    for key, value in sp_raw.items():
        n = STATE_KEYS[key]
        kpk = f"{kp}.setpoints.{key}"
        if isinstance(value, str) and value.strip() == FREE:
            if n not in _RELEASABLE:
                held_by_default = _names([STATE_KEY_OF[m] for m in _RELEASABLE])
                c.fail(kpk, f"'{FREE}' releases a state a leg holds by default (beta at "
                       "0, the airspeed and altitude carried from the leg before, the "
                       "wings level without a heading), and "
                       f"{key} is free unless a leg gives it a set point; allowed "
                       f"'{FREE}' only for {held_by_default}")
            released.append(n)
            continue
        if n == "psi":
            absolute, rel = _parse_heading(c, value, kpk)
            if rel is not None:
                psi_rel = rel
                continue
            setpoints[n] = absolute
            continue
        setpoints[n] = _parse_state_setpoint(c, key, value, kpk, lim, x_box)
    return setpoints, psi_rel, released


def _parse_state_setpoint(c: _Checker, key: str, value, kpk: str, lim, x_box) -> float:
    """One set point other than the heading, in SI: a number in the state's user unit
    inside the envelope and the leg's state bounds ``x_box = (x_lo, x_hi)``."""
    n = STATE_KEYS[key]
    x_lo, x_hi = x_box
    if isinstance(value, str):
        also = f", or '{FREE}'" if n in _RELEASABLE else ""
        c.fail(kpk, f"is {_kind(value)}; allowed: a number in {_unit_word(n)}{also} "
               "(only psi_deg may be relative, like '+90')")
    v = c.number(value, kpk, unit=_unit_word(n))
    v_si = float(from_user_units(n, v))
    lo_env, hi_env = lim.envelope.get(n, (-np.inf, np.inf))
    x_top = x_hi[STATE_INDEX[n]]
    if n == "vt":   # the speed limit's caps: checked at the leg's altitudes instead
        hi_env = lim.notes.get("vt_envelope_max", hi_env)   # (speedfile.check_speeds)
        if x_top == lim.state_bounds["vt"][1]:
            x_top = lim.notes.get("vt_bound_max", x_top)
    if n == "h" and v_si > hi_env + 1e-12:
        c.fail(kpk, f"{_fmt(v)} m is above the {lim.aircraft}'s ceiling "
               f"{_fmt(hi_env)} m ({CEILING_TEXT}); allowed: "
               f"{_fmt(max(lo_env, x_lo[STATE_INDEX[n]]))} to {_fmt(min(hi_env, x_top))} m")
    lo, hi = max(lo_env, x_lo[STATE_INDEX[n]]), min(hi_env, x_top)
    if not lo - 1e-12 <= v_si <= hi + 1e-12:
        lo_u, hi_u = float(to_user_units(n, lo)), float(to_user_units(n, hi))
        c.fail(kpk, f"{_fmt(v)} is outside the envelope and bounds in force; allowed: "
               f"{_fmt(lo_u)} to {_fmt(hi_u)} {_unit_word(n)} (the {lim.aircraft}'s)")
    return v_si


def _parse_q(c: _Checker, raw, kp: str, held: set, route) -> dict:
    """Q weights: for set points only; a set point without one gets the default."""
    q_raw = {}
    if "q" in raw:
        q_raw = c.mapping(raw["q"], f"{kp}.q", (), tuple(STATE_KEY_OF[n]
                                                         for n in STATE_NAMES if n in held))
    q = {}
    for key, value in q_raw.items():
        q[STATE_KEYS[key]] = c.number(value, f"{kp}.q.{key}", lo=0.0)
    for n in STATE_NAMES:
        if n in held and n not in q:
            q[n] = DEFAULT_Q[n]
    if route is None and not any(w > 0 for w in q.values()):
        c.fail(f"{kp}.q", "every weight is 0; allowed: at least one positive Q weight")
    return q


def _parse_r(c: _Checker, raw, kp: str, settings: MPCSettings):
    """R weights: one number for all inputs, or one per input (None: the controller's)."""
    if raw.get("r") is None:
        return None
    r = np.array(settings.r_default, dtype=float)
    rv = raw["r"]
    if isinstance(rv, dict):
        c.mapping(rv, f"{kp}.r", tuple(INPUT_KEYS), ())
        for key, value in rv.items():
            r[INPUT_NAMES.index(INPUT_KEYS[key])] = c.number(value, f"{kp}.r.{key}",
                                                             lo=0.0, lo_open=True)
    else:
        if isinstance(rv, bool) or not isinstance(rv, (int, float)):
            c.fail(f"{kp}.r", f"is {_kind(rv)}; allowed: a number > 0 for all inputs, "
                   f"or a mapping with keys {_names(INPUT_KEYS)}")
        r[:] = c.number(rv, f"{kp}.r", lo=0.0, lo_open=True)
    return r


def _parse_typical(c: _Checker, raw, kp: str) -> dict:
    """A leg's typical deviations (state -> SI value > 0), overriding the controller's."""
    typical = {}
    if raw.get("typical") is not None:
        t_raw = c.mapping(raw["typical"], f"{kp}.typical", (), tuple(STATE_KEYS))
        for key, value in t_raw.items():
            n = STATE_KEYS[key]
            typical[n] = float(from_user_units(
                n, c.number(value, f"{kp}.typical.{key}", lo=0.0, unit=_unit_word(n),
                            lo_open=True)))
    return typical


def _parse_heading(c: _Checker, value, kp):
    """Return (absolute_rad, None) or (None, relative_rad) for a heading set point."""
    allowed = ("allowed: an absolute heading 0 to 360 deg, or a relative one "
               "'+D' / '-D' with D up to 180 deg")
    if isinstance(value, str):
        m = _RELATIVE_HEADING.match(value)
        if not m:
            c.fail(kp, f"{_show(value)} is not a heading; {allowed}")
        rel = float(m.group(2)) * (1.0 if m.group(1) == "+" else -1.0)
    elif isinstance(value, SignedNumber):
        rel = float(value)
    elif isinstance(value, bool) or not isinstance(value, (int, float)):
        c.fail(kp, f"is {_kind(value)}; {allowed}")
    else:
        v = float(value)
        if not 0.0 <= v <= 360.0:
            c.fail(kp, f"{_fmt(v)} is out of range; {allowed}")
        return float(wrap_2pi(math.radians(v))), None
    if not math.isfinite(rel) or abs(rel) > 180.0:
        c.fail(kp, f"{_fmt(rel):s} deg relative is out of range; {allowed}")
    return None, math.radians(rel)


def _parse_end(c: _Checker, raw, kp, held, route=None) -> EndCondition:
    if route is not None and isinstance(raw, dict) and "turns" in raw \
            and not isinstance(route, Loiter):
        c.fail(f"{kp}.turns", "only a loiter leg counts turns; allowed on a goto leg: "
               "duration_s, settled, max_s")
    c.mapping(raw, kp, (), routefile.end_keys(route))
    if route is None and "duration_s" not in raw and "settled" not in raw:
        c.fail(kp, "has neither duration_s nor settled; allowed: duration_s, and/or "
               "settled with max_s")
    end = EndCondition()
    if route is not None:
        end.turns = routefile.parse_turns(c, raw, kp, route)
    if "duration_s" in raw:
        end.duration_s = c.number(raw["duration_s"], f"{kp}.duration_s", 0.0, 3600.0, "s",
                                  lo_open=True)
    if "settled" in raw:
        s = c.mapping(raw["settled"], f"{kp}.settled", ("tolerances", "for_s"), ())
        tol_raw = c.mapping(s["tolerances"], f"{kp}.settled.tolerances", (),
                            tuple(STATE_KEY_OF[n] for n in STATE_NAMES if n in held))
        if not tol_raw:
            c.fail(f"{kp}.settled.tolerances", "is empty; allowed: tolerances for states "
                   "this leg has set points for")
        tol = {}
        for key, value in tol_raw.items():
            n = STATE_KEYS[key]
            tol[n] = float(from_user_units(n, c.number(
                value, f"{kp}.settled.tolerances.{key}", lo=0.0, unit=_unit_word(n),
                lo_open=True)))
        for_s = c.number(s["for_s"], f"{kp}.settled.for_s", 0.0, 3600.0, "s")
        end.settled = SettledCondition(tolerances=tol, for_s=for_s)
        if end.duration_s is None:
            if "max_s" not in raw and route is None:
                c.fail(f"{kp}.max_s", "missing; a leg that ends when settled needs max_s, "
                       "the longest it may last")
        elif "max_s" in raw:
            c.fail(f"{kp}.max_s", "with duration_s the leg lasts exactly duration_s; "
                   "allowed: max_s only when the leg ends on settled")
        if end.duration_s is None and "max_s" in raw:
            end.max_s = c.number(raw["max_s"], f"{kp}.max_s", 0.0, 3600.0, "s", lo_open=True)
            if end.max_s < for_s:
                c.fail(f"{kp}.max_s", f"{_fmt(end.max_s)} s is shorter than settled.for_s "
                       f"{_fmt(for_s)} s; allowed: max_s >= for_s")
    elif "max_s" in raw and route is None:
        c.fail(f"{kp}.max_s", "without settled it has no meaning; allowed: max_s only "
               "together with settled")
    elif "max_s" in raw:
        if end.duration_s is not None:
            c.fail(f"{kp}.max_s", "with duration_s the leg lasts at most duration_s; "
                   "allowed: one of duration_s and max_s")
        end.max_s = c.number(raw["max_s"], f"{kp}.max_s", 0.0, 3600.0, "s", lo_open=True)
    return end
