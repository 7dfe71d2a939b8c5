"""One engine-stand cache for the whole test session: each aircraft is measured once.

The tables go to a temporary folder (removed at exit), never to the user's cache, so
the tests always measure with the code under test.
"""

import atexit
import dataclasses
import shutil
import tempfile

from autopilot.aircraft.propulsion.entry import load_propulsion, locate
from autopilot.aircraft.propulsion.stand import default_recipe
from autopilot.aircraft.propulsion.xml import read_propulsion

_ROOT = []
_LOADED = {}


def cache_root() -> str:
    """The session's cache folder (created on first use)."""
    if not _ROOT:
        _ROOT.append(tempfile.mkdtemp(prefix="autopilot-stand-"))
        atexit.register(shutil.rmtree, _ROOT[0], True)
    return _ROOT[0]


def recipe(name, **changes):
    """The aircraft's default stand recipe with ``changes``."""
    return dataclasses.replace(default_recipe(read_propulsion(*locate(name))), **changes)


def propulsion_of(name, mixture_gain=1.0):
    """``load_propulsion`` of a wheel aircraft, measured once per session."""
    key = (name, mixture_gain)
    if key not in _LOADED:
        _LOADED[key] = load_propulsion(name, recipe=recipe(name, mixture_gain=mixture_gain),
                                       cache_root=cache_root())
    return _LOADED[key]
