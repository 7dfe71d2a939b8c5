"""Mission files: safe YAML loading and validation into :mod:`autopilot.mission.legs`.

A mission file (format in ``docs/missions.md``) names an initial condition, optional
controller-setting overrides and bounds, and an ordered list of legs. Everything a
user writes is in user units with the unit in the key (``h_m``, ``vt_mps``,
``psi_deg``; :mod:`autopilot.mission.keys`); everything stored is in the state
vector's units (SI, radians).

Every mistake a user can make in a file raises :class:`autopilot.errors.AutopilotError`
with one line ``<file>: <key path>: <what is wrong>; allowed <what is allowed>``,
before anything flies.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from autopilot.aircraft.locate import is_dir
from autopilot.errors import AutopilotError
from autopilot.mission import routefile
from autopilot.mission.faultfile import check_sensor_faults, parse_faults
from autopilot.mission.keys import (
    INPUT_KEYS,
    RATE_KEYS,
    STATE_KEY_OF,
    STATE_KEYS,
)
from autopilot.mission.keys import unit_word as _unit_word
from autopilot.mission.legs import (
    DEFAULT_HELD,
    FREE,
    EndCondition,
    InitialCondition,
    Leg,
    Mission,
    PlantLoading,
    SettledCondition,
)
from autopilot.mission.targets import apply_bounds
from autopilot.model.envelope import limits_for
from autopilot.mpc.settings import DEFAULT_Q, MPCSettings
from autopilot.sensors.config import sensor_setting
from autopilot.states import (
    INPUT_NAMES,
    INPUT_USER_UNIT,
    STATE_INDEX,
    STATE_NAMES,
    from_user_units,
    to_user_units,
    wrap_2pi,
)
from autopilot.yamldoc import Checker as _Checker
from autopilot.yamldoc import SignedNumber
from autopilot.yamldoc import fmt as _fmt
from autopilot.yamldoc import join as _join
from autopilot.yamldoc import kind as _kind
from autopilot.yamldoc import names as _names
from autopilot.yamldoc import read_yaml as _read_yaml
from autopilot.yamldoc import show as _show

#: MPCSettings fields a mission may not set under ``controller:`` (they are arrays
#: in SI units; missions give them in user units under ``bounds:`` / ``typical:``)
_ARRAY_SETTINGS = ("u_min", "u_max", "udot_min", "udot_max", "x_min", "x_max", "x_typ",
                   "r_default")

_RELATIVE_HEADING = re.compile(r"^\s*([+-])\s*(\d+(?:\.\d*)?|\.\d+)\s*$")

#: turbulence severities JSBSim's MIL-spec model accepts (docs/jsbsim-c172p.md, Wind and turbulence)
TURBULENCE_SEVERITIES = range(0, 8)


# ---------------------------------------------------------------------------------
# Limits of the file
# ---------------------------------------------------------------------------------

#: JSBSim's integration rate, Hz (docs/jsbsim-c172p.md, Quiet start)
JSBSIM_RATE_HZ = 120
#: the longest prediction horizon a mission may ask for (the QP grows as hp^1.2..2)
MAX_HP = 400
#: ranges of the other integer settings (MPCSettings checks hc <= hp): past these
#: upper limits one control step would take minutes (each is >= 30x the paper's or the
#: default: max_iter 3, substeps 3, OSQP's 4000 iterations, 2 halvings), so a larger
#: value is a typo, not a wish
_INT_SETTING_RANGE = {"hc": (1, MAX_HP), "max_iter": (1, 100), "substeps": (1, 100),
                      "osqp_max_iter": (1, 10**6), "line_search_halvings": (0, 30)}
#: the longest mission name: it names the run directory, <name>-<timestamp>, and a
#: file name has at most 255 bytes
MAX_NAME_CHARS = 100

# ---------------------------------------------------------------------------------
# Loading
# ---------------------------------------------------------------------------------

_TOP_REQUIRED = ("mission", "initial", "legs")
_TOP_OPTIONAL = ("description", "aircraft", "configuration", "controller", "bounds", "plant",
                 "sensors", "faults")
_LEG_REQUIRED = ("name", "setpoints", "end")      # (a route leg needs only its name)
_LEG_OPTIONAL = ("q", "r", "typical", "bounds") + routefile.ROUTE_KEYS


def load_mission(path, *, seed: int | None = None,
                 controller_overrides: dict | None = None, aircraft=None) -> Mission:
    """Read, safely parse and fully validate a mission file.

    Parameters
    ----------
    path : str or Path
        The mission YAML file.
    seed : int, optional
        The flight's seed (the CLI's ``--seed``): overrides the file's turbulence seed
        and the sensors' (``sensors.seed``).
    controller_overrides : dict, optional
        Controller settings overriding the file's ``controller:`` section (the CLI's
        ``--set NAME=VALUE``); validated like the file's.
    aircraft : str or Path, optional
        The aircraft overriding the file's ``aircraft:`` (the CLI's ``--aircraft``);
        the set points are then checked against its envelope.

    Returns
    -------
    Mission

    Raises
    ------
    AutopilotError
        One line naming the file, the key path and what is allowed.
    """
    shown = str(path)
    data = _read_yaml(Path(path), shown)
    if aircraft is not None and isinstance(data, dict):
        data = {**data, "aircraft": str(aircraft)}
        try:
            parse_mission(data, shown, seed=seed)
        except AutopilotError as exc:   # say where the aircraft came from
            raise AutopilotError(str(exc).replace(": aircraft:", ": aircraft (--aircraft):")
                                 ) from None
    if controller_overrides and isinstance(data, dict):
        # Overrides from the command line (autopilot fly --set NAME=VALUE) win over the
        # file's controller: section and are validated with it (the file's own
        # section first, so --set cannot hide a broken one).
        parse_mission(data, shown, seed=seed)
        data = dict(data)
        data["controller"] = {**(data.get("controller") or {}), **controller_overrides}
        try:
            return parse_mission(data, shown, seed=seed)
        except AutopilotError as exc:
            msg = str(exc)
            for key in controller_overrides:  # say where the bad value came from
                msg = msg.replace(f": controller.{key}:", f": controller.{key} (--set):")
            raise AutopilotError(msg) from None
    return parse_mission(data, shown, seed=seed)


def parse_mission(data, shown: str = "<mission>", *, seed: int | None = None) -> Mission:
    """Validate an already-parsed mission mapping (see :func:`load_mission`)."""
    c = _Checker(shown)
    if data is None:
        raise AutopilotError(f"{shown}: the file is empty; allowed: a mapping with keys "
                             f"{_names(_TOP_REQUIRED + _TOP_OPTIONAL)}")
    c.mapping(data, "", _TOP_REQUIRED, _TOP_OPTIONAL)
    name = c.string(data["mission"], "mission")
    if len(name) > MAX_NAME_CHARS:
        c.fail("mission", f"has {len(name)} characters; allowed: a name of at most "
               f"{MAX_NAME_CHARS} characters (it names the run directory)")
    if not re.fullmatch(r"[A-Za-z0-9_.-]+", name):
        c.fail("mission", f"{_show(name)} has characters a directory name should not have; "
               "allowed: letters, digits, '_', '-', '.'")
    description = ""
    if data.get("description") is not None:
        description = c.string(data["description"], "description")
    aircraft, configuration, lim = _parse_aircraft(c, data)
    initial = _parse_initial(c, data["initial"], seed, lim)
    loading = _parse_plant(c, data.get("plant"), lim) if "plant" in data else PlantLoading()
    overrides = _parse_controller(c, data.get("controller"))
    bounds = _parse_bounds(c, data.get("bounds"), "bounds", lim) if "bounds" in data else ({}, {},
                                                                                      {})
    settings = _make_settings(c, overrides, bounds, lim)

    legs_raw = data["legs"]
    if not isinstance(legs_raw, list):
        c.fail("legs", f"is {_kind(legs_raw)}; allowed: a non-empty list of legs")
    if not legs_raw:
        c.fail("legs", "is an empty list; allowed: a non-empty list of legs")
    legs = [_parse_leg(c, raw, f"legs[{i}]", settings, lim) for i, raw in enumerate(legs_raw)]
    routefile.check_routes(c, legs, initial, settings, lim)
    seen = {}
    for i, leg in enumerate(legs):
        if leg.name in seen:
            c.fail(f"legs[{i}].name", f"{_show(leg.name)} is also the name of "
                   f"legs[{seen[leg.name]}]; "
                   "allowed: a name unique within the mission")
        seen[leg.name] = i
    longest_s = float(sum(leg.end.longest_s for leg in legs))
    sensors, sensor_seed = sensor_setting(data.get("sensors"), shown)
    faults = parse_faults(c, data["faults"], longest_s, lim) if "faults" in data else ()
    check_sensor_faults(c, faults, sensors)
    sensor_seed = seed if seed is not None else (sensor_seed or 0)
    return Mission(name=name, path=shown, initial=initial, settings=settings, legs=legs,
                   overrides=overrides, description=description, plant=loading,
                   faults=faults, aircraft=aircraft, configuration=configuration,
                   limits=lim, sensors=sensors, sensor_seed=int(sensor_seed))


#: the aircraft a mission flies when it names none (the paper's)
DEFAULT_AIRCRAFT = "c172p"


def _parse_aircraft(c: _Checker, data):
    """``aircraft:`` (a wheel model or a folder) and ``configuration:``; their limits."""
    aircraft = DEFAULT_AIRCRAFT
    if data.get("aircraft") is not None:
        raw = data["aircraft"]   # a model named by digits reads as a number: 737
        aircraft = (str(raw) if isinstance(raw, int) and not isinstance(raw, bool)
                    else c.string(raw, "aircraft"))
        path = Path(aircraft)
        if not path.is_absolute() and is_dir(Path(c.shown).parent / path):
            aircraft = str(Path(c.shown).parent / path)   # a folder next to the file
    configuration = {}
    if data.get("configuration") is not None:
        raw = data["configuration"]
        if not isinstance(raw, dict) or not raw:
            c.fail("configuration", f"is {_kind(raw)}; allowed: a mapping such as "
                   "{flaps_deg: 10, gear_down: true} (docs/missions.md)")
        for key, value in raw.items():
            if isinstance(value, bool):
                value = 1.0 if value else 0.0
            configuration[str(key)] = c.number(value, _join("configuration", key))
    try:
        lim = limits_for(aircraft, configuration or None)
    except AutopilotError as exc:
        key = "configuration" if str(exc).startswith("configuration") else "aircraft"
        c.fail(key, str(exc))
    return aircraft, configuration, lim


def _parse_plant(c: _Checker, raw, lim) -> PlantLoading:
    """``plant: {payload_kg: .., cg_x_m: ..}``, both optional (the aircraft's ranges)."""
    c.mapping(raw, "plant", (), ("payload_kg", "cg_x_m"))
    out = PlantLoading()
    if raw.get("payload_kg") is not None:
        out.payload_kg = c.number(raw["payload_kg"], "plant.payload_kg", *lim.payload_kg,
                                  "kg")
    if raw.get("cg_x_m") is not None:
        out.cg_x_m = c.number(raw["cg_x_m"], "plant.cg_x_m", *lim.cg_x_m,
                              "m (positive forward)")
    return out


def _parse_initial(c: _Checker, raw, seed, lim) -> InitialCondition:
    c.mapping(raw, "initial", ("h_m", "vt_mps", "psi_deg"), ("wind_ned_mps", "turbulence"))
    lo, hi = lim.envelope["h"]
    h = c.number(raw["h_m"], "initial.h_m", lo, hi, f"m (the {lim.aircraft}'s envelope)")
    lo, hi = lim.envelope["vt"]
    vt = c.number(raw["vt_mps"], "initial.vt_mps", lo, hi,
                  f"m/s (the {lim.aircraft}'s envelope)")
    psi = c.number(raw["psi_deg"], "initial.psi_deg", 0.0, 360.0, "deg")
    wind = (0.0, 0.0, 0.0)
    if raw.get("wind_ned_mps") is not None:
        w = raw["wind_ned_mps"]
        if not isinstance(w, list) or len(w) != 3:
            c.fail("initial.wind_ned_mps", f"is {_kind(w)}; allowed: a list "
                   "[north, east, down] in m/s")
        wind = tuple(c.number(v, f"initial.wind_ned_mps[{i}]", -30.0, 30.0, "m/s")
                     for i, v in enumerate(w))
    severity, file_seed = 0, None
    if raw.get("turbulence") is not None:
        t = c.mapping(raw["turbulence"], "initial.turbulence", ("severity",), ("seed",))
        severity = c.integer(t["severity"], "initial.turbulence.severity",
                             TURBULENCE_SEVERITIES.start, TURBULENCE_SEVERITIES.stop - 1)
        if t.get("seed") is not None:
            file_seed = c.integer(t["seed"], "initial.turbulence.seed", 0, 2**31 - 1)
    return InitialCondition(h_m=h, vt_mps=vt, psi_deg=psi % 360.0, wind_ned_mps=wind,
                            turbulence_severity=severity,
                            seed=seed if seed is not None else file_seed)


def _parse_controller(c: _Checker, raw) -> dict:
    if raw is None:
        return {}
    names = [n for n in MPCSettings.field_names() if n not in _ARRAY_SETTINGS]
    if not isinstance(raw, dict):
        c.fail("controller", f"is {_kind(raw)}; allowed: a mapping of controller settings, "
               "e.g. {dt_s: 0.5, hp: 20} (docs/missions.md lists them)")
    defaults = MPCSettings()
    out = {}
    for key, value in raw.items():
        kp = _join("controller", key)
        if key in _ARRAY_SETTINGS:
            where = "typical:" if key == "x_typ" else "bounds:"
            c.fail(kp, f"is set per state/input in user units under {where}; "
                   f"allowed here: {_names(names)}")
        if key not in names:
            c.fail(kp, f"unknown controller setting; allowed: {_names(names)}")
        default = getattr(defaults, key)
        if isinstance(default, bool):
            if not isinstance(value, bool):
                c.fail(kp, f"is {_kind(value)}; allowed: true or false")
            out[key] = value
        elif isinstance(default, int):
            out[key] = c.integer(value, kp, *_INT_SETTING_RANGE.get(key, (None, None)))
        elif isinstance(default, float):
            out[key] = c.number(value, kp)
        else:
            out[key] = c.string(value, kp)
    return out


def _parse_bounds(c: _Checker, raw, keypath, lim):
    """Parse ``bounds: {inputs: .., rates: .., states: ..}`` into vector units."""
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
            # intersected with the aircraft's physical range, as autopilot.limits does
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


def _make_settings(c: _Checker, overrides: dict, bounds, lim) -> MPCSettings:
    u, udot, xb = bounds
    base = MPCSettings.for_aircraft(lim)
    kwargs = dict(overrides)
    if u:
        kwargs["u_min"], kwargs["u_max"] = apply_bounds(base.u_min, base.u_max, u,
                                                         INPUT_NAMES)
    if udot:
        kwargs["udot_min"], kwargs["udot_max"] = apply_bounds(base.udot_min, base.udot_max,
                                                               udot, INPUT_NAMES)
    if xb:
        kwargs["x_min"], kwargs["x_max"] = apply_bounds(base.x_min, base.x_max, xb,
                                                         STATE_NAMES)
    try:
        settings = MPCSettings.for_aircraft(lim, **kwargs)
    except AutopilotError as exc:
        # MPCSettings names the setting and echoes its value with repr(); the value is
        # the user's (a 130-digit hc, a 5000-character qp_form), so it is shown again
        # here the way every other message shows a user's value
        m = re.fullmatch(r"controller setting '(\w+)' = .*: allowed (.*)", str(exc), re.S)
        key, allowed = (m.group(1), m.group(2)) if m else ("", str(exc))
        if key in _ARRAY_SETTINGS:
            c.fail("bounds", f"are inconsistent; allowed: {allowed}")
        c.fail(_join("controller", key), f"controller setting '{key}' = "
               f"{_show(kwargs.get(key))}: allowed {allowed}")
    # The plant holds each control for whole JSBSim steps of 1/120 s (docs/jsbsim-c172p.md,
    # Quiet start): a control period that is not a multiple of it would make the
    # controller's dT and the flown one differ. (Range first: round(inf) raises.)
    steps = settings.dt_s * JSBSIM_RATE_HZ
    if not (math.isfinite(steps) and 1 - 1e-6 <= steps <= 5 * JSBSIM_RATE_HZ + 1e-6
            and abs(steps - round(steps)) <= 1e-6):
        c.fail("controller.dt_s", f"{_fmt(settings.dt_s)} s; allowed: a whole number of "
               f"JSBSim steps (1/{JSBSIM_RATE_HZ} s), from 1/{JSBSIM_RATE_HZ} s to 5 s")
    if settings.hp > MAX_HP:
        c.fail("controller.hp", f"{_fmt(settings.hp)}; allowed: 1 to {MAX_HP}")
    return settings


def _parse_leg(c: _Checker, raw, kp: str, settings: MPCSettings, lim) -> Leg:
    c.mapping(raw, kp, _LEG_REQUIRED[:1], _LEG_REQUIRED[1:] + _LEG_OPTIONAL)
    route = routefile.parse_route(c, raw, kp)
    if route is None:
        for key in _LEG_REQUIRED[1:]:
            if key not in raw:
                c.fail(f"{kp}.{key}", "missing; this key is required")
    elif isinstance(route, routefile.Loiter) and "end" not in raw:
        c.fail(f"{kp}.end", "missing; a loiter leg needs end: with duration_s or turns "
               "(it circles until then)")
    name = c.string(raw["name"], f"{kp}.name")
    u_b, udot_b, x_b = ({}, {}, {})
    if raw.get("bounds") is not None:
        u_b, udot_b, x_b = _parse_bounds(c, raw["bounds"], f"{kp}.bounds", lim)
    x_lo, x_hi = apply_bounds(settings.x_min, settings.x_max, x_b, STATE_NAMES)

    # set points (a route leg may give none: it holds its path, and beta by default)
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
            if n not in DEFAULT_HELD:
                held_by_default = _names([STATE_KEY_OF[m] for m in DEFAULT_HELD])
                c.fail(kpk, f"'{FREE}' releases a state every leg holds by default, and "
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
        if isinstance(value, str):
            also = f", or '{FREE}'" if n in DEFAULT_HELD else ""
            c.fail(kpk, f"is {_kind(value)}; allowed: a number in {_unit_word(n)}{also} "
                   "(only psi_deg may be relative, like '+90')")
        v = c.number(value, kpk, unit=_unit_word(n))
        v_si = float(from_user_units(n, v))
        lo_env, hi_env = lim.envelope.get(n, (-np.inf, np.inf))
        lo, hi = max(lo_env, x_lo[STATE_INDEX[n]]), min(hi_env, x_hi[STATE_INDEX[n]])
        if not lo - 1e-12 <= v_si <= hi + 1e-12:
            lo_u, hi_u = float(to_user_units(n, lo)), float(to_user_units(n, hi))
            c.fail(kpk, f"{_fmt(v)} is outside the envelope and bounds in force; allowed: "
                   f"{_fmt(lo_u)} to {_fmt(hi_u)} {_unit_word(n)} (the {lim.aircraft}'s)")
        setpoints[n] = v_si
    implied = tuple(n for n in DEFAULT_HELD if n not in setpoints and n not in released)
    for n in implied:
        setpoints[n] = DEFAULT_HELD[n]
    held = set(setpoints) | ({"psi"} if psi_rel is not None else set())

    # Q weights: for set points only; a set point without one gets the default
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

    # R weights: one number for all inputs, or one per input (default: the controller's)
    r = None
    if raw.get("r") is not None:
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

    typical = {}
    if raw.get("typical") is not None:
        t_raw = c.mapping(raw["typical"], f"{kp}.typical", (), tuple(STATE_KEYS))
        for key, value in t_raw.items():
            n = STATE_KEYS[key]
            typical[n] = float(from_user_units(
                n, c.number(value, f"{kp}.typical.{key}", lo=0.0, unit=_unit_word(n),
                            lo_open=True)))

    end = (_parse_end(c, raw["end"], f"{kp}.end", held, route) if "end" in raw
           else EndCondition())
    return Leg(name=name, setpoints=setpoints, psi_relative_rad=psi_rel, q=q, r=r,
               typical=typical, u_bounds=u_b, udot_bounds=udot_b, x_bounds=x_b, end=end,
               implied=implied, released=tuple(released), route=route)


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
            and not isinstance(route, routefile.Loiter):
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


