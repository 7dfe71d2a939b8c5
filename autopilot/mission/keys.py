"""The keys a mission file writes for states, inputs and rates (the unit is in the key).

One place for the names a user types and the log's columns are made of:
``"h_m"`` is state ``"h"`` in metres, ``"de_deg"`` input ``"de"`` in degrees,
``"de_dps"`` its rate.  Everything else in :mod:`autopilot.mission` stores SI and
radians (:mod:`autopilot.core.states`).
"""

from __future__ import annotations

from autopilot.core.states import INPUT_NAMES, INPUT_USER_UNIT, STATE_NAMES, STATE_USER_UNIT


def state_key(n: str) -> str:
    """A state's key in a file and its log column, e.g. ``"vt"`` -> ``"vt_mps"``."""
    return f"{n}_{STATE_USER_UNIT[n]}"


def input_key(n: str) -> str:
    """An input's key in a file, e.g. ``"da"`` -> ``"da_deg"``, ``"thtl"``."""
    return f"{n}_{INPUT_USER_UNIT[n]}" if INPUT_USER_UNIT[n] else n


def rate_key(n: str) -> str:
    """An input rate's key, e.g. ``"de"`` -> ``"de_dps"``, ``"thtl"`` -> ``"thtl_per_s"``."""
    return f"{n}_dps" if INPUT_USER_UNIT[n] == "deg" else f"{n}_per_s"


def setpoint_column(state: str) -> str:
    """Log column of a state's set point, e.g. ``"h"`` -> ``"h_sp_m"``."""
    return f"{state}_sp_{STATE_USER_UNIT[state]}"


#: state key in a mission file -> state name, e.g. "h_m" -> "h"
STATE_KEYS = {state_key(n): n for n in STATE_NAMES}
#: state name -> its key in a mission file / log column stem, e.g. "h" -> "h_m"
STATE_KEY_OF = {n: k for k, n in STATE_KEYS.items()}
#: input key -> input name, e.g. "de_deg" -> "de"
INPUT_KEYS = {input_key(n): n for n in INPUT_NAMES}
INPUT_KEY_OF = {n: k for k, n in INPUT_KEYS.items()}
#: input-rate key -> input name, e.g. "de_dps" -> "de", "thtl_per_s" -> "thtl"
RATE_KEYS = {rate_key(n): n for n in INPUT_NAMES}
RATE_KEY_OF = {n: k for k, n in RATE_KEYS.items()}
#: a state key's unit in words, for messages
UNIT_WORD = {"mps": "m/s", "deg": "deg", "dps": "deg/s", "m": "m"}


def unit_word(state: str) -> str:
    """A state's unit in words, e.g. ``"vt"`` -> ``"m/s"``."""
    return UNIT_WORD[STATE_USER_UNIT[state]]
