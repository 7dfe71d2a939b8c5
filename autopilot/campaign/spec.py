"""Campaign files: load and validate them, and draw each run's dispersed mission.

A campaign file (format in ``docs/campaigns.md``) names a base mission, a run count,
a seed, a list of dispersions and the criteria a run must meet. Run i's values come
from ``numpy.random.SeedSequence([seed, i])`` alone, drawn in file order, so a run is
the same whatever else runs, in which order and on how many workers.

Every mistake in a campaign file is one line ``<file>: <key path>: <what>; allowed:
<what>`` (:class:`autopilot.errors.AutopilotError`), raised before anything flies;
:func:`plan_runs` also validates every run's dispersed mission.
"""

from __future__ import annotations

import copy
import math
import os
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from autopilot.errors import AutopilotError
from autopilot.flightlog import INPUT_COLUMNS, STATE_COLUMNS
from autopilot.mission import (
    STATE_KEY_OF,
    Mission,
    SignedNumber,
    _Checker,
    _fmt,
    _kind,
    _names,
    _read_yaml,
    parse_mission,
    parse_yaml_text,
)
from autopilot.mpc.settings import MPCSettings

#: the most runs one campaign may ask for (a results.csv of ~100 MB)
MAX_RUNS = 100_000
#: campaign seeds, as numpy's SeedSequence takes them (non-negative integers)
MAX_SEED = 2**63 - 1
#: turbulence seeds a mission accepts (``initial.turbulence.seed``)
MAX_TURBULENCE_SEED = 2**31 - 1

_TOP_REQUIRED = ("campaign", "mission", "runs", "seed")
_TOP_OPTIONAL = ("description", "dispersions", "criteria")
KINDS = ("uniform", "normal", "choice", "same_as", "wind", "turbulence")
_CRITERIA = ("settled", "max_abs_dev", "max_abs", "fallbacks")

#: keys a dispersion may add where the base mission lacks them (optional mission keys)
_ADDABLE = {
    (): ("plant", "controller"),
    ("initial",): ("wind_ned_mps", "turbulence"),
    ("initial", "turbulence"): ("seed",),
    ("plant",): ("payload_kg", "cg_x_m"),
    ("controller",): tuple(n for n in MPCSettings.field_names()
                           if n not in ("u_min", "u_max", "udot_min", "udot_max", "x_min",
                                        "x_max", "x_typ")),
}
#: what ``max_abs`` may bound: log columns with a meaningful magnitude
MAX_ABS_KEYS = tuple(k for k in STATE_COLUMNS if k not in ("psi_deg", "xN_m", "yE_m")) \
    + INPUT_COLUMNS

WILD = "*"
_KEY = r"[A-Za-z_][A-Za-z0-9_]*"
_PATH = re.compile(rf"^{_KEY}(?:\.{_KEY}|\[(?:\d+|\*)\])*$")
_STEP = re.compile(rf"\.?({_KEY})|\[(\d+|\*)\]")


# ---------------------------------------------------------------------------------
# Data
# ---------------------------------------------------------------------------------

@dataclass
class Dispersion:
    """One entry of ``dispersions:``.

    Attributes
    ----------
    index : int
        Position in the file (``dispersions[index]``).
    path : str
        The path as written, canonical (e.g. ``legs[*].setpoints.vt_mps``).
    kind : str
        One of :data:`KINDS`.
    params : dict
        The distribution's parameters, validated (numbers as float).
    relative : bool
        Write a signed relative heading (``"+37.5"``).
    locations : list of tuple
        The concrete places in the mission document this dispersion writes.
    columns : tuple of str
        Its ``results.csv`` columns.
    """

    index: int
    path: str
    kind: str
    params: dict
    relative: bool = False
    locations: list = field(default_factory=list)
    columns: tuple = ()


@dataclass
class Criteria:
    """What "passed" means for one run (``criteria:``; docs/campaigns.md).

    Attributes
    ----------
    settled : bool
        Every leg with a settled condition settled.
    max_abs_dev : dict of str to float
        State key -> limit on |state - set point| over every row of the legs that
        hold the state.
    max_abs : dict of str to float
        Log column -> limit on |value| over the whole flight.
    fallbacks : int or None
        Most controller fallbacks allowed over the flight.
    """

    settled: bool = False
    max_abs_dev: dict = field(default_factory=dict)
    max_abs: dict = field(default_factory=dict)
    fallbacks: int | None = None

    def as_dict(self) -> dict:
        """The criteria as plain data (what a worker gets)."""
        return {"settled": self.settled, "max_abs_dev": dict(self.max_abs_dev),
                "max_abs": dict(self.max_abs), "fallbacks": self.fallbacks}


@dataclass
class Campaign:
    """A validated campaign file.

    Attributes
    ----------
    name : str
    path : str
        The campaign file as the user named it.
    text : str
        The campaign file's text (kept with the results for ``--resume``).
    mission_path : str
        The base mission, as shown in messages (relative to the working directory).
    mission_text : str
    base : dict
        The base mission document.
    mission : Mission
        The base mission, validated.
    runs, seed : int
    dispersions : list of Dispersion
    criteria : Criteria
    description : str
    """

    name: str
    path: str
    text: str
    mission_path: str
    mission_text: str
    base: dict
    mission: Mission
    runs: int
    seed: int
    dispersions: list
    criteria: Criteria
    description: str = ""

    @property
    def dispersion_columns(self) -> tuple[str, ...]:
        """Every dispersion's ``results.csv`` columns, in file order."""
        return tuple(c for d in self.dispersions for c in d.columns)


@dataclass
class RunPlan:
    """One run of a campaign: its draws and its dispersed mission.

    Attributes
    ----------
    run : int
    values : dict
        Dispersion column -> the value written into the mission (key's units).
    mission_text : str
        The dispersed mission as YAML (``runs/<run>/mission.yaml``).
    """

    run: int
    values: dict
    mission_text: str


# ---------------------------------------------------------------------------------
# Loading
# ---------------------------------------------------------------------------------

def load_campaign(path, *, runs: int | None = None, text: str | None = None,
                  mission_text: str | None = None, mission_path: str | None = None
                  ) -> Campaign:
    """Read and validate a campaign file and its base mission.

    Parameters
    ----------
    path : str or Path
        The campaign YAML file.
    runs : int, optional
        Run count overriding the file's (``--runs N``).
    text, mission_text, mission_path : str, optional
        The campaign and mission texts to use instead of reading the files (a
        ``--resume`` uses the copies kept in the campaign directory).

    Returns
    -------
    Campaign

    Raises
    ------
    AutopilotError
        One line naming the file, the key path and what is allowed.
    """
    shown = str(path)
    if text is None:
        data = _read_yaml(Path(path), shown, what="campaign")
        text = Path(path).read_text(encoding="utf-8")
    else:
        data = parse_yaml_text(text, shown)
    c = _Checker(shown)
    if data is None:
        raise AutopilotError(f"{shown}: the file is empty; allowed: a mapping with keys "
                             f"{_names(_TOP_REQUIRED + _TOP_OPTIONAL)}")
    c.mapping(data, "", _TOP_REQUIRED, _TOP_OPTIONAL)
    name = c.string(data["campaign"], "campaign")
    if not re.fullmatch(r"[A-Za-z0-9_.-]+", name):
        c.fail("campaign", f"{name!r} has characters a directory name should not have; "
               "allowed: letters, digits, '_', '-', '.'")
    description = ""
    if data.get("description") is not None:
        description = c.string(data["description"], "description")
    n_runs = c.integer(data["runs"], "runs", 1, MAX_RUNS)
    if runs is not None:
        if not 1 <= runs <= MAX_RUNS:
            raise AutopilotError(f"--runs {runs}: allowed an integer from 1 to {MAX_RUNS}")
        n_runs = runs
    seed = c.integer(data["seed"], "seed", 0)
    if seed > MAX_SEED:
        c.fail("seed", f"{seed} is out of range; allowed: an integer from 0 to 2^63 - 1")
    mission_path, mission_text, base, mission = _load_base(c, data["mission"], shown,
                                                           mission_text, mission_path)
    raw = data.get("dispersions")
    if raw is None:
        raw = []
    if not isinstance(raw, list):
        c.fail("dispersions", f"is {_kind(raw)}; allowed: a list of dispersions, each "
               f"{{path: ..., <one of {', '.join(KINDS)}>: ...}}")
    dispersions = [_parse_dispersion(c, d, i, base, mission_path) for i, d in enumerate(raw)]
    _check_overlaps(c, dispersions)
    _check_same_as(c, dispersions)
    criteria = _parse_criteria(c, data.get("criteria"), mission)
    return Campaign(name=name, path=shown, text=text, mission_path=mission_path,
                    mission_text=mission_text, base=base, mission=mission, runs=n_runs,
                    seed=seed, dispersions=dispersions, criteria=criteria,
                    description=description)


def _load_base(c: _Checker, value, shown: str, mission_text, mission_path):
    """The base mission: path relative to the campaign file, read and validated."""
    rel = c.string(value, "mission")
    if mission_path is None:
        mission_path = os.path.normpath(str(Path(shown).parent / rel))
    try:
        if mission_text is None:
            base = _read_yaml(Path(mission_path), mission_path)
            mission_text = Path(mission_path).read_text(encoding="utf-8")
        else:
            base = parse_yaml_text(mission_text, mission_path)
        mission = parse_mission(base, mission_path)
    except AutopilotError as exc:
        c.fail("mission", str(exc))
    return mission_path, mission_text, base, mission


# ---------------------------------------------------------------------------------
# Paths
# ---------------------------------------------------------------------------------

def parse_path(text: str) -> tuple:
    """``"legs[*].setpoints.h_m"`` -> ``("legs", "*", "setpoints", "h_m")``.

    Parameters
    ----------
    text : str

    Returns
    -------
    tuple
        Keys (str), indices (int) and :data:`WILD` for ``[*]``; None if malformed.
    """
    if not isinstance(text, str) or not _PATH.match(text):
        return None
    steps = []
    for m in _STEP.finditer(text):
        if m.group(1) is not None:
            steps.append(m.group(1))
        else:
            steps.append(WILD if m.group(2) == "*" else int(m.group(2)))
    return tuple(steps)


def path_text(steps) -> str:
    """The text of a path or location, e.g. ``legs[0].setpoints.h_m``."""
    out = ""
    for s in steps:
        if isinstance(s, int) or s == WILD:
            out += f"[{s}]"
        else:
            out += f".{s}" if out else s
    return out


def _schema_key(loc) -> tuple:
    """A location with its list indices dropped, for :data:`_ADDABLE`."""
    return tuple(s for s in loc if isinstance(s, str))


def resolve(base: dict, steps) -> list:
    """The concrete locations a path names in a mission document.

    Parameters
    ----------
    base : dict
        The mission document.
    steps : tuple
        From :func:`parse_path`.

    Returns
    -------
    list of tuple
        Locations (keys and indices). A key the base lacks is a location only where
        the mission format has it as an optional key (``_ADDABLE``); under ``[*]``,
        elements without the rest of the path are skipped.

    Raises
    ------
    ValueError
        With what is wrong, when the path cannot be followed.
    """
    frontier = [((), base, False)]
    for step in steps:
        nxt = []
        for loc, node, wild in frontier:
            where = path_text(loc) or "the mission"
            if step == WILD or isinstance(step, int):
                if not isinstance(node, list):
                    raise ValueError(f"{where} is {_kind(node)}, not a list")
                if step == WILD:
                    nxt += [(loc + (j,), el, True) for j, el in enumerate(node)]
                elif step >= len(node):
                    raise ValueError(f"{path_text(loc + (step,))} does not exist: "
                                     f"{where} has {len(node)} element(s)")
                else:
                    nxt.append((loc + (step,), node[step], wild))
                continue
            if node is _MISSING or isinstance(node, dict):
                if node is not _MISSING and step in node:
                    nxt.append((loc + (step,), node[step], wild))
                elif wild:
                    continue
                elif step in _ADDABLE.get(_schema_key(loc), ()):
                    nxt.append((loc + (step,), _MISSING, wild))
                else:
                    raise ValueError(f"{path_text(loc + (step,))} is not in the mission "
                                     "and not an optional key the mission format has there")
            elif not wild:
                raise ValueError(f"{where} is {_kind(node)}, not a mapping")
        frontier = nxt
    if not frontier:
        raise ValueError("matches nothing in the mission")
    return [loc for loc, _, _ in frontier]


class _Missing:
    def __repr__(self):
        return "<missing>"


_MISSING = _Missing()


def _write(doc: dict, loc, value) -> None:
    """Write ``value`` at ``loc`` of ``doc``, creating missing mappings."""
    node = doc
    for s in loc[:-1]:
        if isinstance(node, dict) and node.get(s) is None:
            node[s] = {}
        node = node[s]
    node[loc[-1]] = value


# ---------------------------------------------------------------------------------
# Dispersions
# ---------------------------------------------------------------------------------

def _parse_dispersion(c: _Checker, raw, i: int, base: dict, mission_path: str) -> Dispersion:
    kp = f"dispersions[{i}]"
    c.mapping(raw, kp, ("path",), KINDS + ("relative",))
    kinds = [k for k in KINDS if k in raw]
    if len(kinds) != 1:
        c.fail(kp, f"has {'no distribution' if not kinds else ', '.join(kinds)}; allowed: "
               f"exactly one of {', '.join(KINDS)}")
    kind = kinds[0]
    steps = parse_path(raw["path"])
    if steps is None:
        c.fail(f"{kp}.path", f"{raw['path']!r} is not a path; allowed: keys joined by '.', "
               "list elements as [i] or [*], e.g. legs[*].setpoints.h_m")
    path = path_text(steps)
    try:
        locations = resolve(base, steps)
    except ValueError as exc:
        c.fail(f"{kp}.path", f"{path!r}: {exc} ({mission_path}); allowed: a path to a value "
               "of the mission, or one of initial.wind_ned_mps, initial.turbulence, "
               "plant.payload_kg, plant.cg_x_m, controller.<setting>")
    relative = raw.get("relative", False)
    if not isinstance(relative, bool):
        c.fail(f"{kp}.relative", f"is {_kind(relative)}; allowed: true or false")
    params = _parse_params(c, kind, raw[kind], f"{kp}.{kind}")
    if relative:
        if kind not in ("uniform", "normal", "choice"):
            c.fail(f"{kp}.relative", f"with {kind}; allowed: relative: true with uniform, "
                   "normal or choice")
        if steps[-2:] != ("setpoints", "psi_deg"):
            c.fail(f"{kp}.relative", f"{path!r} is not a heading set point; allowed: "
                   "relative: true on legs[..].setpoints.psi_deg")
    if kind == "wind" and steps != ("initial", "wind_ned_mps"):
        c.fail(f"{kp}.path", f"{path!r} with wind; allowed: a wind dispersion writes "
               "initial.wind_ned_mps")
    if kind == "turbulence" and steps != ("initial", "turbulence"):
        c.fail(f"{kp}.path", f"{path!r} with turbulence; allowed: a turbulence dispersion "
               "writes initial.turbulence")
    columns = {"wind": (f"{path}.speed_mps", f"{path}.from_deg"),
               "turbulence": (f"{path}.severity", f"{path}.seed")}.get(kind, (path,))
    return Dispersion(index=i, path=path, kind=kind, params=params, relative=relative,
                      locations=locations, columns=columns)


def _parse_params(c: _Checker, kind: str, raw, kp: str) -> dict:
    if kind == "uniform":
        lo, hi = c.pair(raw, kp)
        return {"lo": lo, "hi": hi}
    if kind == "normal":
        c.mapping(raw, kp, ("mean", "std"), ("clip",))
        out = {"mean": c.number(raw["mean"], f"{kp}.mean"),
               "std": c.number(raw["std"], f"{kp}.std", lo=0.0), "clip": None}
        if raw.get("clip") is not None:
            out["clip"] = c.pair(raw["clip"], f"{kp}.clip")
        return out
    if kind == "choice":
        if not isinstance(raw, list) or not raw:
            c.fail(kp, f"is {_kind(raw)}; allowed: a non-empty list of values")
        for j, v in enumerate(raw):
            if isinstance(v, (dict, list)) or v is None or (
                    isinstance(v, float) and not math.isfinite(v)):
                c.fail(f"{kp}[{j}]", f"is {_kind(v)}; allowed: a number, a string or "
                       "true/false")
        return {"values": [float(v) if isinstance(v, SignedNumber) else v for v in raw]}
    if kind == "same_as":
        steps = parse_path(raw)
        if steps is None:
            c.fail(kp, f"is {_kind(raw)}; allowed: the path of another dispersion")
        return {"path": path_text(steps)}
    if kind == "wind":
        c.mapping(raw, kp, ("speed_mps", "from_deg"), ())
        speed = c.pair(raw["speed_mps"], f"{kp}.speed_mps", "m/s")
        if speed[0] < 0:
            c.fail(f"{kp}.speed_mps", f"{_fmt(speed[0])} m/s; allowed: speeds >= 0")
        return {"speed": speed, "from": c.pair(raw["from_deg"], f"{kp}.from_deg", "deg")}
    c.mapping(raw, kp, ("severity",), ())
    sev = raw["severity"]
    if not isinstance(sev, list) or len(sev) != 2:
        c.fail(f"{kp}.severity", f"is {_kind(sev)}; allowed: a list [min, max] of integers "
               "0 to 7")
    lo = c.integer(sev[0], f"{kp}.severity[0]", 0, 7)
    hi = c.integer(sev[1], f"{kp}.severity[1]", 0, 7)
    if lo > hi:
        c.fail(f"{kp}.severity", f"min {lo} > max {hi}; allowed: [min, max] with min <= max")
    return {"severity": (lo, hi)}


def _check_overlaps(c: _Checker, dispersions) -> None:
    """No value is written by two dispersions (nor one inside another's)."""
    owner = {}
    for d in dispersions:
        for loc in d.locations:
            for other_loc, j in owner.items():
                n = min(len(loc), len(other_loc))
                if loc[:n] == other_loc[:n]:
                    c.fail(f"dispersions[{d.index}].path", f"{path_text(loc)} is also "
                           f"written by dispersions[{j}] ({dispersions[j].path}); allowed: "
                           "one dispersion per value")
        for loc in d.locations:
            owner[loc] = d.index


def _check_same_as(c: _Checker, dispersions) -> None:
    by_path = {d.path: d for d in dispersions}
    for d in dispersions:
        if d.kind != "same_as":
            continue
        seen = [d.path]
        cur = d
        while cur.kind == "same_as":
            target = cur.params["path"]
            if target not in by_path:
                c.fail(f"dispersions[{cur.index}].same_as", f"{target!r} is not the path of "
                       f"a dispersion; allowed: one of {_names(list(by_path))}")
            if target in seen:
                c.fail(f"dispersions[{d.index}].same_as", "loops: " + " -> ".join(
                    seen + [target]) + "; allowed: a chain that ends at a drawn value")
            seen.append(target)
            cur = by_path[target]


def _parse_criteria(c: _Checker, raw, mission: Mission) -> Criteria:
    out = Criteria()
    if raw is None:
        return out
    c.mapping(raw, "criteria", (), _CRITERIA)
    if raw.get("settled") is not None:
        if not isinstance(raw["settled"], bool):
            c.fail("criteria.settled", f"is {_kind(raw['settled'])}; allowed: true or false")
        out.settled = raw["settled"]
        if out.settled and not any(leg.end.settled is not None for leg in mission.legs):
            c.fail("criteria.settled", f"no leg of {mission.path} has a settled condition; "
                   "allowed: settled: true with a mission whose legs have end.settled")
    held = [STATE_KEY_OF[n] for n in STATE_KEY_OF
            if any(n in leg.held_states for leg in mission.legs)]
    for key, allowed, where in (("max_abs_dev", held, f"states a leg of {mission.path} holds"),
                                ("max_abs", MAX_ABS_KEYS, "log columns")):
        if raw.get(key) is None:
            continue
        m = raw[key]
        if not isinstance(m, dict) or not m:
            c.fail(f"criteria.{key}", f"is {_kind(m)}; allowed: a mapping of {where} "
                   f"({_names(allowed)}) to limits")
        for k, v in m.items():
            if k not in allowed:
                c.fail(f"criteria.{key}.{k}", f"not one of the {where}; allowed: "
                       f"{_names(allowed)}")
            getattr(out, key)[k] = c.number(v, f"criteria.{key}.{k}", lo=0.0, lo_open=True)
    if raw.get("fallbacks") is not None:
        out.fallbacks = c.integer(raw["fallbacks"], "criteria.fallbacks", 0)
    return out


# ---------------------------------------------------------------------------------
# Drawing
# ---------------------------------------------------------------------------------

def _signed(v: float) -> str:
    """A relative heading as the mission format writes it: ``"+37.5"``, ``"-12.25"``."""
    digits = f"{abs(v):.3f}".rstrip("0")
    digits = digits + "0" if digits.endswith(".") else digits
    return ("-" if v < 0 else "+") + digits


def _draw_one(d: Dispersion, rng: np.random.Generator):
    """(value written into the mission, {column: value}) for one non-same_as dispersion."""
    p = d.params
    if d.kind == "uniform":
        v = float(rng.uniform(p["lo"], p["hi"]))
    elif d.kind == "normal":
        v = float(rng.normal(p["mean"], p["std"]))
        if p["clip"] is not None:
            v = float(min(max(v, p["clip"][0]), p["clip"][1]))
    elif d.kind == "choice":
        v = p["values"][int(rng.integers(len(p["values"])))]
    elif d.kind == "wind":
        speed = float(rng.uniform(*p["speed"]))
        frm = float(rng.uniform(*p["from"]))
        # the wind comes FROM frm: the air moves toward frm + 180 deg (NED, down 0)
        to = math.radians(frm + 180.0)
        vec = [speed * math.cos(to), speed * math.sin(to), 0.0]
        return vec, {d.columns[0]: speed, d.columns[1]: frm}
    else:  # turbulence: an integer severity, and a seed of its own for every run
        sev = int(rng.integers(p["severity"][0], p["severity"][1] + 1))
        seed = int(rng.integers(0, MAX_TURBULENCE_SEED + 1))
        return {"severity": sev, "seed": seed}, {d.columns[0]: sev, d.columns[1]: seed}
    if d.relative and isinstance(v, (int, float)) and not isinstance(v, bool):
        text = _signed(float(v))
        return text, {d.path: float(text)}
    if d.path.endswith("psi_deg") and isinstance(v, (int, float)) and not isinstance(v, bool):
        v = float(v) % 360.0  # an absolute heading, on the mission's 0..360 branch
    return v, {d.path: v}


def draw(campaign: Campaign, run: int) -> tuple[dict, dict]:
    """Draw run ``run``'s values and apply them to a copy of the base mission.

    Parameters
    ----------
    campaign : Campaign
    run : int

    Returns
    -------
    (dict, dict)
        The dispersed mission document and {column: value}.
    """
    rng = np.random.default_rng(np.random.SeedSequence([campaign.seed, int(run)]))
    written, values = {}, {}
    for d in campaign.dispersions:  # file order: every kind takes a fixed count of draws
        if d.kind != "same_as":
            written[d.path], cols = _draw_one(d, rng)
            values.update(cols)
    by_path = {d.path: d for d in campaign.dispersions}
    for d in campaign.dispersions:
        if d.kind == "same_as":
            src = by_path[d.params["path"]]
            while src.kind == "same_as":
                src = by_path[src.params["path"]]
            written[d.path] = written[src.path]
            values[d.path] = values[src.columns[0]]
    doc = copy.deepcopy(campaign.base)
    for d in campaign.dispersions:
        for loc in d.locations:
            _write(doc, loc, copy.deepcopy(written[d.path]))
    return doc, {col: values[col] for col in campaign.dispersion_columns}


def _plain(obj, key=None, parent=None):
    """A document safe_dump can write, with relative headings kept relative."""
    if isinstance(obj, dict):
        return {k: _plain(v, k, key) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_plain(v) for v in obj]
    if isinstance(obj, SignedNumber):
        if key == "psi_deg" and parent == "setpoints":
            return _signed(float(obj))
        return float(obj)
    return obj


def mission_yaml(doc: dict, header: str = "") -> str:
    """A mission document as the YAML text of a run's ``mission.yaml``."""
    body = yaml.safe_dump(_plain(doc), sort_keys=False, default_flow_style=None, width=100)
    return header + body


def plan_runs(campaign: Campaign, runs=None) -> list[RunPlan]:
    """Draw every run and validate its dispersed mission before anything flies.

    Parameters
    ----------
    campaign : Campaign
    runs : iterable of int, optional
        The runs to plan (default: all).

    Returns
    -------
    list of RunPlan

    Raises
    ------
    AutopilotError
        One line naming the campaign file, the run, the dispersion and the mission key
        for the first run whose mission is invalid.
    """
    out = []
    for i in (range(campaign.runs) if runs is None else runs):
        doc, values = draw(campaign, i)
        header = (f"# {campaign.name} run {i} (seed {campaign.seed}): {campaign.mission_path} "
                  f"dispersed by {campaign.path}\n")
        text = mission_yaml(doc, header)
        shown = f"{campaign.mission_path} (run {i})"
        try:
            parse_mission(parse_yaml_text(text, shown), shown)
        except AutopilotError as exc:
            raise AutopilotError(_blame(campaign, i, values, str(exc), shown)) from None
        out.append(RunPlan(run=i, values=values, mission_text=text))
    return out


def _blame(campaign: Campaign, run: int, values: dict, msg: str, shown: str) -> str:
    """Name the dispersion whose value made run ``run``'s mission invalid."""
    key = msg[len(shown) + 2:].split(": ", 1)[0] if msg.startswith(shown + ": ") else ""
    for d in campaign.dispersions:
        for loc in d.locations:
            t = path_text(loc)
            if key == t or key.startswith(t + ".") or key.startswith(t + "[") or \
                    t.startswith(key + ".") or t.startswith(key + "["):
                drawn = ", ".join(f"{_show(values[col])}" for col in d.columns)
                return (f"{campaign.path}: dispersions[{d.index}] ({d.path}): run {run} draws "
                        f"{drawn}, which makes the mission invalid: {msg}")
    drawn = ", ".join(f"{col} = {_show(v)}" for col, v in values.items())
    return f"{campaign.path}: dispersions: run {run} ({drawn}) makes the mission invalid: {msg}"


def _show(v) -> str:
    return _fmt(v) if isinstance(v, float) else repr(v) if isinstance(v, str) else str(v)
