"""What the commands tell a user on the terminal besides their results.

A first run after an install compiles the model and the controller (numba, about 15 s
on this project's 2-core machine, docs/performance.md) before anything else shows:
:func:`compile_notice` says so first.
"""

from __future__ import annotations

import sys

from autopilot.model.jit import cache_is_warm, mark_cache_warm

__all__ = ["compile_notice", "mark_cache_warm"]


def compile_notice(quiet: bool = False) -> bool:
    """Say "compiling" on a cold numba cache (a first run), before its silent seconds.

    Parameters
    ----------
    quiet : bool
        Print nothing (the command's ``--quiet``).

    Returns
    -------
    bool
        Whether the cache was cold (the caller marks it warm when its work is done:
        :func:`autopilot.model.jit.mark_cache_warm`).
    """
    cold = not cache_is_warm()
    if cold and not quiet:
        print("autopilot: compiling the model and the controller (first run only, about "
              "15 s)", file=sys.stderr, flush=True)
    return cold


#: ``--aircraft``'s help, shared by every command that takes it
AIRCRAFT_HELP = ("a JSBSim wheel aircraft (c172p, c182, pa28, J3Cub, t6texan2, 737, ...) or "
                 "an aircraft folder laid out like one; overrides the file's aircraft:")


def aircraft_arg(value):
    """``--aircraft``: a folder that exists as an absolute path (a model name otherwise);
    None stays None (the file's own)."""
    if value is None:
        return None
    from pathlib import Path

    from autopilot.aircraft.locate import is_dir

    return str(Path(value).resolve()) if is_dir(value) else str(value)
