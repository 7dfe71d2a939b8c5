"""Mission files: safe YAML loading, validation into dataclasses, and the leg sequencer.

A mission file (format in ``docs/missions.md``) names an initial condition, optional
controller-setting overrides and bounds, and an ordered list of legs. Everything a
user writes is in user units with the unit in the key (``h_m``, ``vt_mps``,
``psi_deg``); everything stored here is in the state vector's units (SI, radians).

Every mistake a user can make in a file raises :class:`autopilot.errors.AutopilotError`
with one line ``<file>: <key path>: <what is wrong>; allowed <what is allowed>``,
before anything flies.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from autopilot import limits
from autopilot.errors import AutopilotError
from autopilot.mpc.settings import MPCSettings
from autopilot.mpc.target import Target
from autopilot.states import (
    INPUT_NAMES,
    INPUT_USER_UNIT,
    NU,
    NX,
    PSI,
    STATE_INDEX,
    STATE_NAMES,
    STATE_USER_UNIT,
    from_user_units,
    to_user_units,
    wrap_2pi,
    wrap_pi,
)

# ---------------------------------------------------------------------------------
# User-facing key names (the unit is part of the key)
# ---------------------------------------------------------------------------------

#: state key in a mission file -> state name, e.g. "h_m" -> "h"
STATE_KEYS = {f"{n}_{STATE_USER_UNIT[n]}": n for n in STATE_NAMES}
#: state name -> its key in a mission file / log column stem, e.g. "h" -> "h_m"
STATE_KEY_OF = {n: k for k, n in STATE_KEYS.items()}
#: input key -> input name, e.g. "de_deg" -> "de"
INPUT_KEYS = {(f"{n}_{INPUT_USER_UNIT[n]}" if INPUT_USER_UNIT[n] else n): n
              for n in INPUT_NAMES}
INPUT_KEY_OF = {n: k for k, n in INPUT_KEYS.items()}
#: input-rate key -> input name, e.g. "de_dps" -> "de", "thtl_per_s" -> "thtl"
RATE_KEYS = {(f"{n}_dps" if INPUT_USER_UNIT[n] == "deg" else f"{n}_per_s"): n
             for n in INPUT_NAMES}
RATE_KEY_OF = {n: k for k, n in RATE_KEYS.items()}

#: MPCSettings fields a mission may not set under ``controller:`` (they are arrays
#: in SI units; missions give them in user units under ``bounds:`` / ``typical:``)
_ARRAY_SETTINGS = ("u_min", "u_max", "udot_min", "udot_max", "x_min", "x_max", "x_typ")

_RELATIVE_HEADING = re.compile(r"^\s*([+-])\s*(\d+(?:\.\d*)?|\.\d+)\s*$")

#: turbulence severities JSBSim's MIL-spec model accepts (REFERENCE, Wind and turbulence)
TURBULENCE_SEVERITIES = range(0, 8)


# ---------------------------------------------------------------------------------
# Data
# ---------------------------------------------------------------------------------

@dataclass
class InitialCondition:
    """Where the flight starts: straight and level, trimmed by the plant.

    Attributes
    ----------
    h_m, vt_mps, psi_deg : float
        Altitude above sea level, true airspeed and true heading.
    wind_ned_mps : tuple of 3 float
        Steady wind, NED, the direction the air moves toward.
    turbulence_severity : int
        MIL-spec turbulence severity 0 (off) .. 7.
    seed : int or None
        Turbulence random seed.
    """

    h_m: float = 1000.0
    vt_mps: float = 45.0
    psi_deg: float = 0.0
    wind_ned_mps: tuple = (0.0, 0.0, 0.0)
    turbulence_severity: int = 0
    seed: int | None = None

    def plant_kwargs(self) -> dict:
        """Keyword arguments for ``C172Plant.reset``."""
        return {"h_m": self.h_m, "vt_mps": self.vt_mps, "psi_deg": self.psi_deg,
                "wind_ned_mps": tuple(self.wind_ned_mps),
                "turbulence_severity": self.turbulence_severity, "seed": self.seed}


@dataclass
class PlantLoading:
    """Plant-only loading (``plant:``): the controller's model is not told.

    Attributes
    ----------
    payload_kg : float
        Mass added at the CG (negative: removed), kg; ``limits.PAYLOAD_KG``.
    cg_x_m : float
        CG shift along body x, positive forward, m; ``limits.CG_X_M``.
    """

    payload_kg: float = 0.0
    cg_x_m: float = 0.0

    def plant_kwargs(self) -> dict:
        """Keyword arguments for ``C172Plant.reset``."""
        return {"payload_kg": self.payload_kg, "cg_x_m": self.cg_x_m}


@dataclass
class SettledCondition:
    """Named states within tolerances of their set points for ``for_s`` seconds.

    Attributes
    ----------
    tolerances : dict of str to float
        State name -> tolerance in state units (radians for angles).
    for_s : float
        How long every named state must stay inside its tolerance.
    """

    tolerances: dict
    for_s: float


@dataclass
class EndCondition:
    """When a leg ends.

    ``duration_s`` alone: a fixed length. ``settled`` with ``max_s``: the leg ends
    when settled, or at ``max_s`` marked not settled. ``duration_s`` with ``settled``:
    a fixed length, with settling measured and reported but not ending the leg.

    Attributes
    ----------
    duration_s : float or None
    settled : SettledCondition or None
    max_s : float or None
    """

    duration_s: float | None = None
    settled: SettledCondition | None = None
    max_s: float | None = None

    @property
    def ends_on_settled(self) -> bool:
        """True when settling ends the leg (rather than a fixed duration)."""
        return self.settled is not None and self.duration_s is None

    @property
    def longest_s(self) -> float:
        """The longest this leg can last."""
        return self.duration_s if self.duration_s is not None else self.max_s


@dataclass
class Leg:
    """One leg of a mission, in state units (SI, radians).

    Attributes
    ----------
    name : str
    setpoints : dict of str to float
        State name -> absolute set point. The heading is absolute here unless
        ``psi_relative_rad`` is set.
    psi_relative_rad : float or None
        Heading set point relative to the heading at the start of the leg.
    q : dict of str to float
        State name -> Q weight (eq. 41's Q(i,i)); the other states get 0.
    r : (4,) array
        R weights per input (eq. 32).
    typical : dict of str to float
        State name -> typical deviation overriding the controller default.
    u_bounds, udot_bounds, x_bounds : dict of str to (float, float)
        Per-leg bound overrides (input, input rate, state), in vector units.
    end : EndCondition
    """

    name: str
    setpoints: dict
    q: dict
    end: EndCondition
    r: np.ndarray = field(default_factory=lambda: np.full(NU, 0.1))
    psi_relative_rad: float | None = None
    typical: dict = field(default_factory=dict)
    u_bounds: dict = field(default_factory=dict)
    udot_bounds: dict = field(default_factory=dict)
    x_bounds: dict = field(default_factory=dict)

    @property
    def held_states(self) -> tuple[str, ...]:
        """States this leg has set points for, in state-vector order."""
        return tuple(n for n in STATE_NAMES if n in self.setpoints
                     or (n == "psi" and self.psi_relative_rad is not None))


@dataclass
class Mission:
    """A validated mission.

    Attributes
    ----------
    name : str
    path : str
        The file it came from (as given by the user), for messages and the summary.
    initial : InitialCondition
    settings : MPCSettings
        Controller settings with the file's overrides and mission-wide bounds.
    overrides : dict
        The ``controller:`` overrides exactly as the file gave them.
    legs : list of Leg
    description : str
    plant : PlantLoading
        The plant-only loading (``plant:``; default: the aircraft as it comes).
    """

    name: str
    path: str
    initial: InitialCondition
    settings: MPCSettings
    legs: list
    overrides: dict = field(default_factory=dict)
    description: str = ""
    plant: PlantLoading = field(default_factory=PlantLoading)

    def plant_kwargs(self) -> dict:
        """Keyword arguments for ``C172Plant.reset``: initial condition and loading."""
        return {**self.initial.plant_kwargs(), **self.plant.plant_kwargs()}

    @property
    def longest_s(self) -> float:
        """The longest the mission can last (sum of the legs' longest)."""
        return float(sum(leg.end.longest_s for leg in self.legs))


# ---------------------------------------------------------------------------------
# Safe YAML
# ---------------------------------------------------------------------------------

class SignedNumber(float):
    """A number written with an explicit sign (``+90``, ``-45``) in the YAML source.

    Behaves as a float; the heading set point reads the sign as "relative".
    """


class _MissionLoader(yaml.SafeLoader):
    """yaml.SafeLoader that rejects duplicate keys and remembers explicit signs.

    Being a SafeLoader, no tag can construct a Python object.
    """


def _construct_number(loader, node):
    text = loader.construct_scalar(node)
    if node.tag.endswith(":int"):
        try:
            value = float(yaml.SafeLoader.construct_yaml_int(loader, node))
        except OverflowError:
            raise yaml.constructor.ConstructorError(
                None, None, f"the integer {str(text)[:20]}... is too large",
                node.start_mark) from None
    else:
        value = yaml.SafeLoader.construct_yaml_float(loader, node)
    if str(text).strip()[:1] in "+-" and math.isfinite(value):
        return SignedNumber(value)
    if node.tag.endswith(":int"):
        return int(value)
    return value


def _construct_mapping(loader, node, deep=False):
    loader.flatten_mapping(node)
    out = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=deep)
        try:
            hash(key)
        except TypeError:
            raise yaml.constructor.ConstructorError(
                None, None, "found an unhashable key", key_node.start_mark) from None
        if key in out:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r}", key_node.start_mark)
        out[key] = loader.construct_object(value_node, deep=deep)
    return out


_MissionLoader.add_constructor("tag:yaml.org,2002:int", _construct_number)
_MissionLoader.add_constructor("tag:yaml.org,2002:float", _construct_number)
_MissionLoader.add_constructor("tag:yaml.org,2002:map", _construct_mapping)


#: JSBSim's integration rate, Hz (REFERENCE: default dt 1/120 s)
JSBSIM_RATE_HZ = 120
#: the longest prediction horizon a mission may ask for (the QP grows as hp^1.2..2)
MAX_HP = 400

#: a mission file is a few kB; anything past this is not one (and /dev/zero never ends)
MAX_MISSION_BYTES = 1 << 20


def _read_yaml(path: Path, shown: str, what: str = "mission"):
    allowed = f"allowed: a {what} YAML file"
    try:
        if not path.exists():
            raise AutopilotError(f"{shown}: no such file; {allowed}")
        if path.is_dir():
            raise AutopilotError(f"{shown}: is a directory; {allowed}")
        if not path.is_file():  # a FIFO or a device would block or never end
            raise AutopilotError(f"{shown}: is not a regular file; {allowed}")
        if path.stat().st_size > MAX_MISSION_BYTES:
            raise AutopilotError(f"{shown}: is {path.stat().st_size} bytes; allowed: a "
                                 f"{what} YAML file of at most {MAX_MISSION_BYTES} bytes")
        raw = path.read_bytes()
    except OSError as exc:
        raise AutopilotError(f"{shown}: cannot read ({exc.strerror or exc}); "
                             f"{allowed}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise AutopilotError(f"{shown}: byte {exc.start} is not UTF-8; "
                             "allowed: a UTF-8 text file") from None
    return parse_yaml_text(text, shown)


def parse_yaml_text(text: str, shown: str):
    """Parse YAML text as mission files are parsed: safe, no duplicate keys, signs kept.

    Parameters
    ----------
    text : str
    shown : str
        The name used in messages.

    Returns
    -------
    object
        The parsed document (numbers written with an explicit sign are
        :class:`SignedNumber`).

    Raises
    ------
    AutopilotError
        One line with the line and column of a syntax error.
    """
    try:
        data = yaml.load(text, Loader=_MissionLoader)  # noqa: S506 - a SafeLoader
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark else ""
        problem = " ".join(str(exc.problem or exc.context or "invalid YAML").split())
        raise AutopilotError(f"{shown}: {where}YAML error: {problem}; "
                             "allowed: plain YAML mappings, lists, numbers and "
                             "strings (no tags)") from None
    except yaml.YAMLError as exc:
        raise AutopilotError(f"{shown}: YAML error: {' '.join(str(exc).split())}") from None
    return data


# ---------------------------------------------------------------------------------
# Validation helpers
# ---------------------------------------------------------------------------------

class _Checker:
    """Builds one-line errors ``<file>: <key path>: <message>``."""

    def __init__(self, shown: str):
        self.shown = shown

    def fail(self, keypath: str, message: str):
        raise AutopilotError(f"{self.shown}: {keypath}: {message}")

    def mapping(self, value, keypath, required=(), optional=()):
        if not isinstance(value, dict):
            self.fail(keypath, f"is {_kind(value)}; allowed: a mapping with keys "
                      f"{_names(tuple(required) + tuple(optional))}")
        allowed = tuple(required) + tuple(optional)
        for key in value:
            if key not in allowed:
                self.fail(_join(keypath, key), f"unknown key; allowed: {_names(allowed)}")
        for key in required:
            if key not in value:
                self.fail(_join(keypath, key), "missing; this key is required")
        return value

    def number(self, value, keypath, lo=None, hi=None, unit="", lo_open=False):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(keypath, f"is {_kind(value)}; allowed: a number{_range(lo, hi, unit)}")
        v = float(value)
        if not math.isfinite(v):
            self.fail(keypath, f"{value!r} is not finite; allowed: a number"
                      f"{_range(lo, hi, unit)}")
        if (lo is not None and (v < lo or (lo_open and v <= lo))) or (hi is not None
                                                                      and v > hi):
            self.fail(keypath, f"{_fmt(v)} is out of range; allowed: "
                      f"{_range(lo, hi, unit, lo_open).strip(' ,')}")
        return v

    def integer(self, value, keypath, lo=None, hi=None):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or \
                not math.isfinite(value) or float(value) != int(value):
            self.fail(keypath, f"is {_kind(value)}; allowed: an integer{_range(lo, hi)}")
        v = int(value)
        if (lo is not None and v < lo) or (hi is not None and v > hi):
            self.fail(keypath, f"{v} is out of range; allowed: {_range(lo, hi).strip(' ,')}")
        return v

    def string(self, value, keypath):
        if not isinstance(value, str) or not value.strip():
            self.fail(keypath, f"is {_kind(value)}; allowed: a non-empty string")
        return value

    def pair(self, value, keypath, unit=""):
        if not isinstance(value, (list, tuple)) or len(value) != 2:
            self.fail(keypath, f"is {_kind(value)}; allowed: a list [min, max]"
                      + (f" in {unit}" if unit else ""))
        lo = self.number(value[0], f"{keypath}[0]", unit=unit)
        hi = self.number(value[1], f"{keypath}[1]", unit=unit)
        if lo > hi:
            self.fail(keypath, f"min {_fmt(lo)} > max {_fmt(hi)}; allowed: [min, max] "
                      "with min <= max")
        return lo, hi


def _kind(value) -> str:
    if value is None:
        return "empty"
    if isinstance(value, bool):
        return f"the boolean {str(value).lower()}"
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, (list, tuple)):
        return "a list"
    if isinstance(value, str):
        return f"the string {value!r}"
    if isinstance(value, (int, float)):
        return f"the number {_fmt(float(value))}"
    return f"a {type(value).__name__}"


def _fmt(v: float) -> str:
    return f"{v:g}"


def _range(lo=None, hi=None, unit="", lo_open=False) -> str:
    u = f" {unit}" if unit else ""
    if lo is not None and hi is not None:
        if lo_open:
            return f" > {_fmt(lo)} and <= {_fmt(hi)}{u}"
        return f" from {_fmt(lo)} to {_fmt(hi)}{u}"
    if lo is not None:
        return f" {'>' if lo_open else '>='} {_fmt(lo)}{u}"
    if hi is not None:
        return f" <= {_fmt(hi)}{u}"
    return f" in {unit}" if unit else ""


def _names(keys) -> str:
    return ", ".join(str(k) for k in keys) if keys else "(none)"


def _join(keypath: str, key) -> str:
    return f"{keypath}.{key}" if keypath else str(key)


def _unit_word(state: str) -> str:
    return {"mps": "m/s", "deg": "deg", "dps": "deg/s", "m": "m"}[STATE_USER_UNIT[state]]


# ---------------------------------------------------------------------------------
# Loading
# ---------------------------------------------------------------------------------

_TOP_REQUIRED = ("mission", "initial", "legs")
_TOP_OPTIONAL = ("description", "controller", "bounds", "plant")
_LEG_REQUIRED = ("name", "setpoints", "q", "end")
_LEG_OPTIONAL = ("r", "typical", "bounds")


def load_mission(path, *, seed: int | None = None,
                 controller_overrides: dict | None = None) -> Mission:
    """Read, safely parse and fully validate a mission file.

    Parameters
    ----------
    path : str or Path
        The mission YAML file.
    seed : int, optional
        Turbulence seed overriding the file's (the CLI's ``--seed``).
    controller_overrides : dict, optional
        Controller settings overriding the file's ``controller:`` section (the CLI's
        ``--set NAME=VALUE``); validated like the file's.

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
    if not re.fullmatch(r"[A-Za-z0-9_.-]+", name):
        c.fail("mission", f"{name!r} has characters a directory name should not have; "
               "allowed: letters, digits, '_', '-', '.'")
    description = ""
    if data.get("description") is not None:
        description = c.string(data["description"], "description")
    initial = _parse_initial(c, data["initial"], seed)
    loading = _parse_plant(c, data.get("plant")) if "plant" in data else PlantLoading()
    overrides = _parse_controller(c, data.get("controller"))
    bounds = _parse_bounds(c, data.get("bounds"), "bounds") if "bounds" in data else ({}, {},
                                                                                      {})
    settings = _make_settings(c, overrides, bounds)

    legs_raw = data["legs"]
    if not isinstance(legs_raw, list):
        c.fail("legs", f"is {_kind(legs_raw)}; allowed: a non-empty list of legs")
    if not legs_raw:
        c.fail("legs", "is an empty list; allowed: a non-empty list of legs")
    legs = [_parse_leg(c, raw, f"legs[{i}]", settings) for i, raw in enumerate(legs_raw)]
    seen = {}
    for i, leg in enumerate(legs):
        if leg.name in seen:
            c.fail(f"legs[{i}].name", f"{leg.name!r} is also the name of legs[{seen[leg.name]}]; "
                   "allowed: a name unique within the mission")
        seen[leg.name] = i
    return Mission(name=name, path=shown, initial=initial, settings=settings, legs=legs,
                   overrides=overrides, description=description, plant=loading)


def _parse_plant(c: _Checker, raw) -> PlantLoading:
    """``plant: {payload_kg: .., cg_x_m: ..}``, both optional (limits.PAYLOAD_KG, CG_X_M)."""
    c.mapping(raw, "plant", (), ("payload_kg", "cg_x_m"))
    out = PlantLoading()
    if raw.get("payload_kg") is not None:
        out.payload_kg = c.number(raw["payload_kg"], "plant.payload_kg", *limits.PAYLOAD_KG,
                                  "kg")
    if raw.get("cg_x_m") is not None:
        out.cg_x_m = c.number(raw["cg_x_m"], "plant.cg_x_m", *limits.CG_X_M,
                              "m (positive forward)")
    return out


def _parse_initial(c: _Checker, raw, seed) -> InitialCondition:
    c.mapping(raw, "initial", ("h_m", "vt_mps", "psi_deg"), ("wind_ned_mps", "turbulence"))
    lo, hi = limits.ENVELOPE["h"]
    h = c.number(raw["h_m"], "initial.h_m", lo, hi, "m")
    lo, hi = limits.ENVELOPE["vt"]
    vt = c.number(raw["vt_mps"], "initial.vt_mps", lo, hi, "m/s")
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
        c.fail("controller", f"is {_kind(raw)}; allowed: a mapping of controller settings "
               f"({_names(names)})")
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
            out[key] = c.integer(value, kp)
        elif isinstance(default, float):
            out[key] = c.number(value, kp)
        else:
            out[key] = c.string(value, kp)
    return out


def _parse_bounds(c: _Checker, raw, keypath):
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
            plo, phi_ = limits.PHYSICAL_U_MIN[i], limits.PHYSICAL_U_MAX[i]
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


def _apply_bounds(base_lo, base_hi, overrides, names):
    lo, hi = np.array(base_lo, dtype=float), np.array(base_hi, dtype=float)
    for n, (a, b) in overrides.items():
        lo[names.index(n)], hi[names.index(n)] = a, b
    return lo, hi


def _make_settings(c: _Checker, overrides: dict, bounds) -> MPCSettings:
    u, udot, xb = bounds
    base = MPCSettings()
    kwargs = dict(overrides)
    if u:
        kwargs["u_min"], kwargs["u_max"] = _apply_bounds(base.u_min, base.u_max, u,
                                                         INPUT_NAMES)
    if udot:
        kwargs["udot_min"], kwargs["udot_max"] = _apply_bounds(base.udot_min, base.udot_max,
                                                               udot, INPUT_NAMES)
    if xb:
        kwargs["x_min"], kwargs["x_max"] = _apply_bounds(base.x_min, base.x_max, xb,
                                                         STATE_NAMES)
    try:
        settings = MPCSettings(**kwargs)
    except AutopilotError as exc:
        m = re.search(r"setting '(\w+)'", str(exc))
        key = m.group(1) if m else ""
        keypath = "bounds" if key in _ARRAY_SETTINGS else _join("controller", key)
        c.fail(keypath, str(exc))
    # The plant holds each control for whole JSBSim steps of 1/120 s (REFERENCE: Quiet
    # start, default dt): a control period that is not a multiple of it would make the
    # controller's dT and the flown one differ.
    steps = settings.dt_s * JSBSIM_RATE_HZ
    if abs(steps - round(steps)) > 1e-6 or not 1 <= round(steps) <= 5 * JSBSIM_RATE_HZ:
        c.fail("controller.dt_s", f"{settings.dt_s:g} s; allowed: a whole number of "
               f"JSBSim steps (1/{JSBSIM_RATE_HZ} s), from 1/{JSBSIM_RATE_HZ} s to 5 s")
    if settings.hp > MAX_HP:
        c.fail("controller.hp", f"{settings.hp}; allowed: 1 to {MAX_HP}")
    return settings


def _parse_leg(c: _Checker, raw, kp: str, settings: MPCSettings) -> Leg:
    c.mapping(raw, kp, _LEG_REQUIRED, _LEG_OPTIONAL)
    name = c.string(raw["name"], f"{kp}.name")
    u_b, udot_b, x_b = ({}, {}, {})
    if raw.get("bounds") is not None:
        u_b, udot_b, x_b = _parse_bounds(c, raw["bounds"], f"{kp}.bounds")
    x_lo, x_hi = _apply_bounds(settings.x_min, settings.x_max, x_b, STATE_NAMES)

    # set points
    sp_raw = c.mapping(raw["setpoints"], f"{kp}.setpoints", (), tuple(STATE_KEYS))
    if not sp_raw:
        c.fail(f"{kp}.setpoints", "is empty; allowed: at least one state set point, "
               f"keys {_names(STATE_KEYS)}")
    setpoints, psi_rel = {}, None
    for key, value in sp_raw.items():
        n = STATE_KEYS[key]
        kpk = f"{kp}.setpoints.{key}"
        if n == "psi":
            absolute, rel = _parse_heading(c, value, kpk)
            if rel is not None:
                psi_rel = rel
                continue
            setpoints[n] = absolute
            continue
        if isinstance(value, str):
            c.fail(kpk, f"is the string {value!r}; allowed: a number in {_unit_word(n)} "
                   "(only psi_deg may be relative, like '+90')")
        v = c.number(value, kpk, unit=_unit_word(n))
        v_si = float(from_user_units(n, v))
        lo_env, hi_env = limits.ENVELOPE.get(n, (-np.inf, np.inf))
        lo, hi = max(lo_env, x_lo[STATE_INDEX[n]]), min(hi_env, x_hi[STATE_INDEX[n]])
        if not lo - 1e-12 <= v_si <= hi + 1e-12:
            lo_u, hi_u = float(to_user_units(n, lo)), float(to_user_units(n, hi))
            c.fail(kpk, f"{_fmt(v)} is outside the envelope and bounds in force; allowed: "
                   f"{_fmt(lo_u)} to {_fmt(hi_u)} {_unit_word(n)}")
        setpoints[n] = v_si
    held = set(setpoints) | ({"psi"} if psi_rel is not None else set())

    # Q weights: one per set point, no more, no fewer
    q_raw = c.mapping(raw["q"], f"{kp}.q", (), tuple(STATE_KEY_OF[n] for n in STATE_NAMES
                                                     if n in held))
    q = {}
    for key, value in q_raw.items():
        q[STATE_KEYS[key]] = c.number(value, f"{kp}.q.{key}", lo=0.0)
    for n in STATE_NAMES:
        if n in held and n not in q:
            c.fail(f"{kp}.q.{STATE_KEY_OF[n]}", "missing; every set point needs a Q weight "
                   "(0 leaves the state free)")
    if not any(w > 0 for w in q.values()):
        c.fail(f"{kp}.q", "every weight is 0; allowed: at least one positive Q weight")

    # R weights: one number for all inputs, or one per input
    r = np.full(NU, 0.1)
    if raw.get("r") is not None:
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

    end = _parse_end(c, raw["end"], f"{kp}.end", held)
    return Leg(name=name, setpoints=setpoints, psi_relative_rad=psi_rel, q=q, r=r,
               typical=typical, u_bounds=u_b, udot_bounds=udot_b, x_bounds=x_b, end=end)


def _parse_heading(c: _Checker, value, kp):
    """Return (absolute_rad, None) or (None, relative_rad) for a heading set point."""
    allowed = ("allowed: an absolute heading 0 to 360 deg, or a relative one "
               "'+D' / '-D' with D up to 180 deg")
    if isinstance(value, str):
        m = _RELATIVE_HEADING.match(value)
        if not m:
            c.fail(kp, f"{value!r} is not a heading; {allowed}")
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


def _parse_end(c: _Checker, raw, kp, held) -> EndCondition:
    c.mapping(raw, kp, (), ("duration_s", "settled", "max_s"))
    if "duration_s" not in raw and "settled" not in raw:
        c.fail(kp, "has neither duration_s nor settled; allowed: duration_s, and/or "
               "settled with max_s")
    end = EndCondition()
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
            if "max_s" not in raw:
                c.fail(f"{kp}.max_s", "missing; a leg that ends when settled needs max_s, "
                       "the longest it may last")
        elif "max_s" in raw:
            c.fail(f"{kp}.max_s", "with duration_s the leg lasts exactly duration_s; "
                   "allowed: max_s only when the leg ends on settled")
        if end.duration_s is None:
            end.max_s = c.number(raw["max_s"], f"{kp}.max_s", 0.0, 3600.0, "s", lo_open=True)
            if end.max_s < for_s:
                c.fail(f"{kp}.max_s", f"{_fmt(end.max_s)} s is shorter than settled.for_s "
                       f"{_fmt(for_s)} s; allowed: max_s >= for_s")
    elif "max_s" in raw:
        c.fail(f"{kp}.max_s", "without settled it has no meaning; allowed: max_s only "
               "together with settled")
    return end


# ---------------------------------------------------------------------------------
# The sequencer
# ---------------------------------------------------------------------------------

@dataclass
class ActiveLeg:
    """A leg being flown: its resolved set points and the controller target.

    Attributes
    ----------
    index : int
    leg : Leg
    t_start_s : float
    x_sp : (12,) array
        Absolute set points (state units); only ``held`` states matter.
    held : tuple of str
    target : Target
    """

    index: int
    leg: Leg
    t_start_s: float
    x_sp: np.ndarray
    held: tuple
    target: Target


@dataclass
class LegRecord:
    """What happened on a leg, for the summary.

    Attributes
    ----------
    index, name : int, str
    t_start_s, t_end_s : float
        Mission time; ``t_end_s`` is None while the leg flies.
    ended_by : str
        ``"duration"``, ``"settled"``, ``"max_s"``; or how the flight stopped
        (``"plant_health"``, ``"interrupted"``, ``"error"``).
    settled : bool or None
        None when the leg has no settled condition.
    settled_at_s : float or None
        Time since the leg's start when the named states entered the tolerance band
        they then stayed in for ``for_s``.
    x_sp : dict of str to float
        Resolved set points in user units, keyed like log columns (``h_sp_m``).
    """

    index: int
    name: str
    t_start_s: float
    t_end_s: float | None = None
    ended_by: str = ""
    settled: bool | None = None
    settled_at_s: float | None = None
    x_sp: dict = field(default_factory=dict)


def setpoint_column(state: str) -> str:
    """Log column of a state's set point, e.g. ``"h"`` -> ``"h_sp_m"``."""
    return f"{state}_sp_{STATE_USER_UNIT[state]}"


def make_target(leg: Leg, x_sp: np.ndarray, settings: MPCSettings) -> Target:
    """Build the controller target of a leg (SI, radians)."""
    q = np.zeros(NX)
    for n, w in leg.q.items():
        q[STATE_INDEX[n]] = w
    x_typ = None
    if leg.typical:
        x_typ = np.array(settings.x_typ, dtype=float)
        for n, v in leg.typical.items():
            x_typ[STATE_INDEX[n]] = v
    kw = {}
    if leg.u_bounds:
        kw["u_min"], kw["u_max"] = _apply_bounds(settings.u_min, settings.u_max,
                                                 leg.u_bounds, INPUT_NAMES)
    if leg.udot_bounds:
        kw["udot_min"], kw["udot_max"] = _apply_bounds(settings.udot_min, settings.udot_max,
                                                       leg.udot_bounds, INPUT_NAMES)
    if leg.x_bounds:
        kw["x_min"], kw["x_max"] = _apply_bounds(settings.x_min, settings.x_max,
                                                 leg.x_bounds, STATE_NAMES)
    return Target(x_sp=np.array(x_sp, dtype=float), q=q, r=np.array(leg.r, dtype=float),
                  x_typ=x_typ, **kw)


def state_errors(x: np.ndarray, x_sp: np.ndarray, states) -> dict:
    """Errors x - x_sp of the named states, heading wrapped to (-pi, pi]."""
    out = {}
    for n in states:
        i = STATE_INDEX[n]
        e = float(x[i] - x_sp[i])
        out[n] = float(wrap_pi(e)) if i == PSI else e
    return out


class Sequencer:
    """Walks a mission's legs, switching on their end conditions.

    Call :meth:`update` once per control step with the mission time and the plant
    state; it returns the leg to fly from that time, or None when the mission is over.

    Parameters
    ----------
    mission : Mission
    """

    #: slack on time comparisons, seconds (control steps are floating-point sums)
    EPS_S = 1e-6

    def __init__(self, mission: Mission):
        self.mission = mission
        self.records: list[LegRecord] = []
        self.active: ActiveLeg | None = None
        self.done = False
        self._in_band_since: float | None = None

    def update(self, t_s: float, x: np.ndarray) -> ActiveLeg | None:
        """Advance the sequencer to time ``t_s`` with state ``x``.

        Parameters
        ----------
        t_s : float
            Mission time, seconds since the start of the first leg.
        x : (12,) array
            Plant state (SI, radians).

        Returns
        -------
        ActiveLeg or None
            The leg in force from ``t_s`` on; None once the last leg has ended.
        """
        if self.done:
            return None
        if self.active is None:
            self._start(0, t_s, x)
        # a leg may end the instant it starts only on an already-met zero-length hold;
        # loop so consecutive legs that end at once are all recorded in order
        while True:
            ended_by = self._check_end(t_s, x)
            if ended_by is None:
                return self.active
            self._finish(t_s, ended_by)
            nxt = self.active.index + 1
            if nxt >= len(self.mission.legs):
                self.done = True
                self.active = None
                return None
            self._start(nxt, t_s, x)

    def stop(self, t_s: float, reason: str) -> None:
        """End the flight early (plant health, interrupt): close the active leg."""
        if self.active is not None and not self.done:
            self._finish(t_s, reason)
            self.active = None
        self.done = True

    # -- internals ---------------------------------------------------------------
    def _start(self, index: int, t_s: float, x: np.ndarray) -> None:
        leg = self.mission.legs[index]
        x_sp = np.array(x, dtype=float)  # states without a set point: irrelevant (q=0)
        for n, v in leg.setpoints.items():
            x_sp[STATE_INDEX[n]] = v
        if leg.psi_relative_rad is not None:
            x_sp[PSI] = wrap_2pi(float(x[PSI]) + leg.psi_relative_rad)
        held = leg.held_states
        target = make_target(leg, x_sp, self.mission.settings)
        self.active = ActiveLeg(index=index, leg=leg, t_start_s=float(t_s), x_sp=x_sp,
                                held=held, target=target)
        rec = LegRecord(index=index, name=leg.name, t_start_s=float(t_s),
                        settled=(False if leg.end.settled is not None else None),
                        x_sp={setpoint_column(n): float(to_user_units(n, x_sp[STATE_INDEX[n]]))
                              for n in held})
        self.records.append(rec)
        self._in_band_since = None

    def _check_end(self, t_s: float, x: np.ndarray) -> str | None:
        a = self.active
        end = a.leg.end
        elapsed = t_s - a.t_start_s
        rec = self.records[-1]
        if end.settled is not None and not rec.settled:
            errs = state_errors(x, a.x_sp, end.settled.tolerances)
            inside = all(abs(errs[n]) <= tol for n, tol in end.settled.tolerances.items())
            if not inside:
                self._in_band_since = None
            else:
                if self._in_band_since is None:
                    self._in_band_since = t_s
                if t_s - self._in_band_since >= end.settled.for_s - self.EPS_S:
                    rec.settled = True
                    rec.settled_at_s = self._in_band_since - a.t_start_s
                    if end.ends_on_settled:
                        return "settled"
        if end.duration_s is not None and elapsed >= end.duration_s - self.EPS_S:
            return "duration"
        if end.duration_s is None and elapsed >= end.max_s - self.EPS_S:
            return "max_s"
        return None

    def _finish(self, t_s: float, ended_by: str) -> None:
        rec = self.records[-1]
        rec.t_end_s = float(t_s)
        rec.ended_by = ended_by
