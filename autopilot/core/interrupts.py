"""Ctrl-C held back across statements that must happen together.

Python runs its SIGINT handler between any two bytecodes, so a Ctrl-C can land between
writing a log row and counting it.  :func:`sigint_deferred` blocks SIGINT at the
operating system for the statements of its block (where the platform can: POSIX); a
Ctrl-C pressed meanwhile is delivered, and raised as ``KeyboardInterrupt``, right after.
"""

from __future__ import annotations

import contextlib
import signal


@contextlib.contextmanager
def sigint_deferred():
    """Hold a Ctrl-C back until the block is done (a no-op where SIGINT cannot be
    blocked).

    Yields
    ------
    None
    """
    if not hasattr(signal, "pthread_sigmask"):
        yield
        return
    old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


__all__ = ["sigint_deferred"]
