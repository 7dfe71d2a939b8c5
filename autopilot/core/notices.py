"""Long work announced before it starts, to whoever listens (the command line).

The library does seconds of silent work the first time it meets an aircraft: it
measures the engines on a JSBSim test stand, compiles the aircraft's model (numba)
and trims it across the envelope.  The code that is about to start such work calls
:func:`announce`; a command installs a listener with :func:`listening` (it prints the
text on stderr), and library use without one stays silent.
"""

from __future__ import annotations

from contextlib import contextmanager

_LISTENERS: list = []


def announce(text: str) -> None:
    """Tell every listener that long work starts now.

    Parameters
    ----------
    text : str
        One line: what is done and how long it takes, e.g. ``"first use of the c182:
        ... (about 40 s)"``.
    """
    for listener in list(_LISTENERS):
        listener(text)


@contextmanager
def listening(listener):
    """Call ``listener(text)`` for every :func:`announce` inside the ``with`` block.

    Parameters
    ----------
    listener : callable
        Takes the announced line.

    Yields
    ------
    callable
        The listener.
    """
    _LISTENERS.append(listener)
    try:
        yield listener
    finally:
        _LISTENERS.remove(listener)
