"""Paths into a mission document: ``a.b[i]``, ``[*]`` for every element.

A dispersion's ``path`` names the values it writes (docs/campaigns.md, "Paths").
"""

from __future__ import annotations

import re

from autopilot.control.mpc.settings import MPCSettings
from autopilot.core.yamldoc import kind as _kind

#: keys a dispersion may add where the base mission lacks them (optional mission keys)
ADDABLE = {
    (): ("plant", "controller"),
    ("initial",): ("wind_ned_mps", "turbulence"),
    ("initial", "turbulence"): ("seed",),
    ("plant",): ("payload_kg", "cg_x_m"),
    ("controller",): tuple(n for n in MPCSettings.field_names()
                           if n not in ("u_min", "u_max", "udot_min", "udot_max", "x_min",
                                        "x_max", "x_typ")),
}
#: what ``max_abs`` may bound: log columns with a meaningful magnitude

WILD = "*"
_KEY = r"[A-Za-z_][A-Za-z0-9_]*"
_PATH = re.compile(rf"^{_KEY}(?:\.{_KEY}|\[(?:\d+|\*)\])*$")
_STEP = re.compile(rf"\.?({_KEY})|\[(\d+|\*)\]")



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


#: A key longer than this is shown cut in messages (a typo'd key can be any length).
KEY_SHOWN_CHARS = 40


def path_text(steps, cut: bool = False) -> str:
    """The text of a path or location, e.g. ``legs[0].setpoints.h_m``.

    With ``cut``, a key over :data:`KEY_SHOWN_CHARS` characters is shortened with
    ``...``, so an error naming it stays one short line.
    """
    out = ""
    for s in steps:
        if isinstance(s, int) or s == WILD:
            out += f"[{s}]"
        else:
            if cut and len(s) > KEY_SHOWN_CHARS:
                s = s[:KEY_SHOWN_CHARS] + "..."
            out += f".{s}" if out else s
    return out


def _schema_key(loc) -> tuple:
    """A location with its list indices dropped, for :data:`ADDABLE`."""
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
        the mission format has it as an optional key (``ADDABLE``); under ``[*]``,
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
            where = path_text(loc, cut=True) or "the mission"
            if step == WILD or isinstance(step, int):
                if not isinstance(node, list):
                    raise ValueError(f"{where} is {_kind(node)}, not a list")
                if step == WILD:
                    nxt += [(loc + (j,), el, True) for j, el in enumerate(node)]
                elif step >= len(node):
                    raise ValueError(f"{path_text(loc + (step,), cut=True)} does not exist: "
                                     f"{where} has {len(node)} element(s)")
                else:
                    nxt.append((loc + (step,), node[step], wild))
                continue
            if node is MISSING or isinstance(node, dict):
                if node is not MISSING and step in node:
                    nxt.append((loc + (step,), node[step], wild))
                elif wild:
                    continue
                elif step in ADDABLE.get(_schema_key(loc), ()):
                    nxt.append((loc + (step,), MISSING, wild))
                else:
                    raise ValueError(f"{path_text(loc + (step,), cut=True)} is not in the mission "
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


MISSING = _Missing()


def write_at(doc: dict, loc, value) -> None:
    """Write ``value`` at ``loc`` of ``doc``, creating missing mappings."""
    node = doc
    for s in loc[:-1]:
        if isinstance(node, dict) and node.get(s) is None:
            node[s] = {}
        node = node[s]
    node[loc[-1]] = value


