"""What the commands tell a user on the terminal besides their results.

Long silent work is announced before it starts and, on a stream that is not a
terminal (CI, a pipe), followed by a plain progress line at least every
:data:`HEARTBEAT_S` of wall time (:class:`Heartbeat`):

- a first run after an install compiles the package's kernels (numba), and the first
  flight of each aircraft compiles that aircraft's model for the controller:
  :func:`compile_notice` says so first, with the time measured for it
  (docs/performance.md, "Start-up and the compile cache");
- the first use of an aircraft measures its engines and derives its envelope
  (:mod:`autopilot.model.envelope` announces it through :mod:`autopilot.core.notices`;
  :func:`printing_notices` prints it).
"""

from __future__ import annotations

import sys
import threading
import time
from contextlib import contextmanager

from autopilot.core.notices import listening

__all__ = ["FlightState", "Heartbeat", "announce_first_use", "compile_notice",
           "mark_cache_warm", "printing_notices"]

#: a plain progress line at least this often (wall time, s) when stderr is no terminal
HEARTBEAT_S = 5.0
#: the package's first compile, measured on this project's 2-core machine (c172p)
KERNELS_TEXT = "first run only, about 15-40 s"
#: an aircraft's first flight after its first use, measured likewise
FIRST_FLIGHT_TEXT = "first flight of this aircraft only, about 5-35 s"

_PENDING: list = []   # flight markers to write once the flight has compiled
_SHOWN: set = set()   # the notices printed in this process


def _flight_marker(aircraft, configuration):
    from autopilot.core import cache
    from autopilot.model.envelope import cache_key_of

    name, key = cache_key_of(aircraft, configuration)
    return name, cache.folder("aircraft") / f"{cache.safe_name(name)}_flown_{key}"


def compile_notice(quiet: bool = False, aircraft=None, configuration=None) -> bool:
    """Say "compiling" before a cold start's silent seconds (a first run, or the first
    flight of an aircraft).

    Parameters
    ----------
    quiet : bool
        Print nothing (the command's ``--quiet``).
    aircraft : str or Path, optional
        The aircraft about to fly (its model compiles on its first flight).
    configuration : dict, optional
        Its configuration.

    Returns
    -------
    bool
        Whether anything was cold (the caller calls :func:`mark_cache_warm` when its
        work is done).
    """
    from autopilot.core.jit import cache_is_warm  # imports numba: not for --help

    kernels_cold = not cache_is_warm()
    name, marker = (None, None) if aircraft is None else _flight_marker(aircraft,
                                                                        configuration)
    first_flight = marker is not None and not marker.exists()
    if first_flight:
        _PENDING.append(marker)
    elif marker is not None:
        from autopilot.core.cache import mark_used

        mark_used(marker)
    if quiet or not (kernels_cold or first_flight):
        return kernels_cold or first_flight
    if kernels_cold:
        text = f"compiling the model and the controller ({KERNELS_TEXT})"
    else:
        text = f"compiling the {name}'s model for the controller ({FIRST_FLIGHT_TEXT})"
    print(f"autopilot: {text}", file=sys.stderr, flush=True)
    return True


def mark_cache_warm() -> None:
    """Record that the kernels (and the aircraft flown) are compiled and cached."""
    from autopilot.core.jit import mark_cache_warm as mark_kernels_warm

    mark_kernels_warm()
    while _PENDING:
        marker = _PENDING.pop()
        try:
            marker.touch()
        except OSError:
            pass   # a read-only cache: the notice comes again next time


def announce_first_use(mission_file, aircraft=None) -> None:
    """Announce an aircraft's first use before the mission is read in full (that read
    imports the controller, a second or more on a busy machine, then derives the
    aircraft's limits): the notice comes first.  Says nothing when the file cannot be
    read or the aircraft is known; reading the mission reports any error.

    Parameters
    ----------
    mission_file : str or Path
    aircraft : str, optional
        ``--aircraft`` (overrides the file's).
    """
    from pathlib import Path

    from autopilot.core.notices import announce
    from autopilot.core.yamldoc import parse_yaml
    from autopilot.model.envelope import first_use_text, is_derived

    path = Path(mission_file)
    try:   # a regular file of a mission's size only (a FIFO would block the open)
        if not path.is_file() or path.stat().st_size > 1_000_000:
            return
        data = parse_yaml(path.read_text(encoding="utf-8"), str(mission_file))
        name = str(aircraft or data.get("aircraft") or "c172p")
        near = Path(mission_file).parent / name   # a folder next to the file
        if aircraft is None and not Path(name).is_absolute() and near.is_dir():
            name = str(near)
        conf = {str(k): float(v) for k, v in (data.get("configuration") or {}).items()}
        if not is_derived(name, conf or None):
            announce(first_use_text(Path(name).name))
    except Exception:  # noqa: BLE001, S110 - the full read reports what is wrong
        pass


@contextmanager
def printing_notices(quiet: bool = False, heartbeat=None):
    """Print what :func:`autopilot.core.notices.announce` announces inside the block.

    Parameters
    ----------
    quiet : bool
        Print nothing.
    heartbeat : Heartbeat, optional
        Also told what is being done (its plain lines name it).

    Yields
    ------
    None
    """
    def show(text):
        if heartbeat is not None:
            heartbeat.doing = text.split(":")[0].split(" (")[0]
        if quiet or text in _SHOWN:   # said once per process (announced early, nested)
            return
        _SHOWN.add(text)
        print(f"autopilot: {text}", file=sys.stderr, flush=True)
    with listening(show):
        yield


class Heartbeat:
    """A plain progress line every few seconds of wall time, for a stream that is not a
    terminal (a terminal gets the redrawn bar instead).

    Parameters
    ----------
    stream : file
    text : callable
        ``text()`` -> the line's state, e.g. ``"t = 12.0 s, leg 1/3 climb, 24 steps"``;
        None: the line names :attr:`doing`.
    interval_s : float
        Seconds between lines.

    Attributes
    ----------
    doing : str
        What the command is doing before ``text`` has a state (set by the caller).
    """

    def __init__(self, stream, text=None, interval_s: float = HEARTBEAT_S):
        self.stream, self.text, self.interval_s = stream, text, float(interval_s)
        self.doing = "starting"
        self._stop = threading.Event()
        self._thread = None
        self.t0 = time.perf_counter()

    def line(self) -> str:
        """The progress line now."""
        state = self.text() if self.text is not None else None
        wall = time.perf_counter() - self.t0
        return f"autopilot: [{wall:5.0f} s wall] {state or self.doing}"

    def _run(self):
        while not self._stop.wait(self.interval_s):
            self.stream.write(self.line() + "\n")
            self.stream.flush()

    def __enter__(self):
        self._thread = threading.Thread(target=self._run, name="heartbeat", daemon=True)
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
        return False


class FlightState:
    """What a flight has flown so far, for :class:`Heartbeat`'s plain lines: called as
    a flight's ``progress(t_s, total_s, leg_index, leg_name)`` every step.

    Parameters
    ----------
    n_legs : int
        The mission's leg count.
    """

    def __init__(self, n_legs: int):
        self.n_legs, self.steps, self.state = int(n_legs), 0, None

    def __call__(self, t_s, total_s, leg_index, leg_name):
        """Record one step."""
        self.steps += 1
        self.state = (float(t_s), float(total_s), int(leg_index), str(leg_name))

    def text(self):
        """``"t = 12.0 of 300 s, leg 1/3 climb, 24 steps"``; None before the first step."""
        if self.state is None:
            return None
        t_s, total_s, k, name = self.state
        return (f"t = {t_s:.1f} of {total_s:.0f} s, leg {k + 1}/{self.n_legs} {name}, "
                f"{self.steps} steps")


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
