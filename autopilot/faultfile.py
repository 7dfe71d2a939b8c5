"""The ``faults:`` section of a mission file: validation into :class:`Fault` records.

Format in ``docs/missions.md`` ("Faults"); what the faults do in flight in
:mod:`autopilot.faults`.  Every mistake is one line naming ``faults[i].<key>``, what
is wrong and what is allowed (:class:`autopilot.yamldoc.Checker`), before anything
flies.
"""

from __future__ import annotations

from autopilot import limits
from autopilot.faults import (
    DEFAULT_ANNOUNCE_S,
    FAULT_KINDS,
    INPUT_KEYS,
    SENSOR_MODES,
    STATE_KEYS,
    UNIT_WORD,
    Fault,
    input_key,
    state_key,
)
from autopilot.states import INPUT_NAMES, INPUT_USER_UNIT, STATE_USER_UNIT
from autopilot.yamldoc import fmt, kind, names, show

#: the longest detection delay a file may ask for, s
MAX_ANNOUNCE_S = 60.0
#: the longest fault, s (a leg lasts at most 3600 s too)
MAX_FOR_S = 3600.0
#: the most faults one mission may list
MAX_FAULTS = 100
#: the largest sensor bias, in the state key's unit (m/s, deg, deg/s, m): beyond it a
#: reading is no longer "biased" but meaningless
BIAS_LIMIT = {"mps": 100.0, "deg": 180.0, "dps": 360.0, "m": 10000.0}

_COMMON_KEYS = ("at_s", "kind")
#: per kind: (required keys, optional keys) besides at_s and kind
_KIND_KEYS = {
    "engine": ((), ("announce_s",)),
    "jam": (("input", "value"), ("for_s", "announce_s")),
    "sensor": (("state", "mode"), ("value", "for_s")),
    "solver": ((), ("for_s",)),
}


def parse_faults(c, raw, longest_s: float) -> tuple[Fault, ...]:
    """Validate a mission's ``faults:`` list.

    Parameters
    ----------
    c : autopilot.yamldoc.Checker
        The mission's checker (names the file in every error).
    raw : object
        The parsed ``faults:`` value.
    longest_s : float
        The longest the mission can last: no fault may start at or after it.

    Returns
    -------
    tuple of Fault

    Raises
    ------
    autopilot.errors.AutopilotError
        One line naming ``faults[i].<key>`` and what is allowed.
    """
    if raw is None:
        return ()
    if not isinstance(raw, list):
        c.fail("faults", f"is {kind(raw)}; allowed: a list of faults in time order, e.g. "
               "[{at_s: 30, kind: engine}]")
    if len(raw) > MAX_FAULTS:
        c.fail("faults", f"lists {len(raw)} faults; allowed: at most {MAX_FAULTS}")
    faults = tuple(_parse_fault(c, item, f"faults[{i}]", i, longest_s)
                   for i, item in enumerate(raw))
    _check_together(c, faults)
    return faults


def _parse_fault(c, raw, kp: str, index: int, longest_s: float) -> Fault:
    if not isinstance(raw, dict):
        c.fail(kp, f"is {kind(raw)}; allowed: a mapping with keys at_s, kind and the "
               "kind's own keys")
    if "kind" not in raw:
        c.fail(f"{kp}.kind", f"missing; allowed: {names(FAULT_KINDS)}")
    k = raw["kind"]
    if not isinstance(k, str) or k not in FAULT_KINDS:
        c.fail(f"{kp}.kind", f"{show(k) if isinstance(k, str) else kind(k)} is not a fault "
               f"kind; allowed: {names(FAULT_KINDS)}")
    required, optional = _KIND_KEYS[k]
    if k == "engine" and "for_s" in raw:
        c.fail(f"{kp}.for_s", "an engine fault lasts to the end (the engine stays "
               f"stopped); allowed keys: {names(_COMMON_KEYS + optional)}")
    c.mapping(raw, kp, _COMMON_KEYS + required, optional)
    at_s = c.number(raw["at_s"], f"{kp}.at_s", 0.0, None, "s")
    if at_s >= longest_s:
        c.fail(f"{kp}.at_s", f"{fmt(at_s)} s is not before the mission's end; allowed: "
               f"0 to < {fmt(longest_s)} s (the longest the legs can last)")
    fields = {"index": index, "kind": k, "at_s": at_s}
    if "for_s" in raw:
        fields["for_s"] = c.number(raw["for_s"], f"{kp}.for_s", 0.0, MAX_FOR_S, "s",
                                   lo_open=True)
    if k in ("engine", "jam"):
        fields["announce_s"] = DEFAULT_ANNOUNCE_S
        if "announce_s" in raw:
            fields["announce_s"] = c.number(raw["announce_s"], f"{kp}.announce_s", 0.0,
                                            MAX_ANNOUNCE_S, "s")
    if k == "jam":
        fields["input"] = _pick(c, raw["input"], f"{kp}.input", INPUT_KEYS, "an input")
        i = INPUT_NAMES.index(fields["input"])
        lo, hi = float(limits.PHYSICAL_U_MIN[i]), float(limits.PHYSICAL_U_MAX[i])
        unit = "deg (Stevens-Lewis signs, the c172p's range)" if INPUT_USER_UNIT[
            fields["input"]] else "(the throttle's range)"
        fields["value"] = c.number(raw["value"], f"{kp}.value", lo, hi, unit)
    if k == "sensor":
        fields["state"] = n = _pick(c, raw["state"], f"{kp}.state", STATE_KEYS, "a state")
        mode = raw["mode"]
        if not isinstance(mode, str) or mode not in SENSOR_MODES:
            c.fail(f"{kp}.mode", f"{show(mode) if isinstance(mode, str) else kind(mode)} is "
                   f"not a sensor mode; allowed: {names(SENSOR_MODES)}")
        fields["mode"] = mode
        if mode == "bias":
            lim = BIAS_LIMIT[STATE_USER_UNIT[n]]
            if "value" not in raw:
                c.fail(f"{kp}.value", f"missing; mode bias needs it: the offset, from "
                       f"{fmt(-lim)} to {fmt(lim)} {UNIT_WORD[STATE_USER_UNIT[n]]}")
            fields["value"] = c.number(raw["value"], f"{kp}.value", -lim, lim,
                                       UNIT_WORD[STATE_USER_UNIT[n]])
        elif "value" in raw:
            c.fail(f"{kp}.value", f"has no meaning for mode {mode}; allowed: value only "
                   "with mode bias")
    return Fault(**fields)


def _pick(c, value, kp: str, keys: dict, what: str) -> str:
    if not isinstance(value, str) or value not in keys:
        shown = show(value) if isinstance(value, str) else kind(value)
        c.fail(kp, f"{shown} is not {what}; allowed: {names(keys)}")
    return keys[value]


def _check_together(c, faults) -> None:
    """Time order, one engine fault, no two faults of one input, state or solver at once."""
    engine = None
    for k, f in enumerate(faults):
        kp = f"faults[{k}]"
        if k and f.at_s < faults[k - 1].at_s:
            c.fail(f"{kp}.at_s", f"{fmt(f.at_s)} s is before faults[{k - 1}].at_s "
                   f"{fmt(faults[k - 1].at_s)} s; allowed: faults in time order")
        if f.kind == "engine":
            if engine is not None:
                c.fail(f"{kp}.kind", f"a second engine fault (faults[{engine.index}] "
                       "stops the engine for good); allowed: one engine fault")
            engine = f
        for other in faults[:k]:
            same = (f.kind == other.kind and (
                (f.kind == "jam" and f.input == other.input)
                or (f.kind == "sensor" and f.state == other.state)
                or f.kind == "solver"))
            if same and other.end_s > f.at_s + 1e-9:
                where, what = {"jam": ("input", f"{input_key(f.input or 'thtl')} is "
                                                "jammed"),
                               "sensor": ("state", f"the {state_key(f.state or 'vt')} "
                                                   "sensor has failed")
                               }.get(f.kind, ("at_s", "the solver is failing"))
                c.fail(f"{kp}.{where}", f"{what} already, by faults[{other.index}] until "
                       f"{_until(other)}; allowed: one such fault at a time (this one "
                       "after that one ends)")
    if engine is not None:
        for f in faults:
            if f.kind == "jam" and f.input == "thtl" and f.end_s > engine.at_s + 1e-9:
                c.fail(f"faults[{f.index}].input", f"a throttle jam lasting until "
                       f"{_until(f)}, past the engine fault at {fmt(engine.at_s)} s; "
                       "allowed: a throttle jam that ends before the engine stops")


def _until(f: Fault) -> str:
    return "the end" if f.for_s is None else f"{fmt(f.end_s)} s"
