"""Pacing a flight to wall time (``autopilot fly --realtime [FACTOR]``).

Unpaced, the loop runs as fast as the controller allows (~230x real time), which is a
blur in FlightGear. A :class:`Pacer` advances the plant for the flight loop and
sleeps so that wall time never runs ahead of simulated time / FACTOR; it never
changes what is flown (same steps, same controls, same JSBSim steps).

Each control period is advanced in a few chunks of whole JSBSim steps, each about one
display frame (1/60 s) of wall time, with a sleep after each: the FlightGear packets
(60 per simulated second, ``JSBSimPlant.enable_flightgear``) then leave evenly instead
of in one burst per control period. The controller's step takes its time from the
start of each period; the chunks behind their time then follow without sleeping until
the period is back on schedule. A period whose work
(controller step, logging, plant advance) takes longer than dT / FACTOR is *late*:
it is counted, and the schedule restarts from the moment it ended, so a late period
is never made up by running faster than FACTOR afterwards.
"""

from __future__ import annotations

import math
import time

#: wall time of one display frame the chunks aim at, s: FlightGear's native-fdm socket
#: is read at 60 Hz in the command line of docs/flightgear.md, and
#: the plant sends 60 packets per simulated second (JSBSimPlant.enable_flightgear)
FRAME_WALL_S = 1.0 / 60.0


def parse_factor(text) -> float:
    """A ``--realtime`` FACTOR: a positive finite number (the speed-up over real time).

    Parameters
    ----------
    text : str or float

    Returns
    -------
    float

    Raises
    ------
    ValueError
        With a message saying what is allowed (the CLI shows it on one line).
    """
    try:
        factor = float(text)
    except (TypeError, ValueError):
        factor = math.nan
    if not (math.isfinite(factor) and factor > 0.0):
        raise ValueError(f"{str(text)!r} is not a speed-up factor; allowed: a positive "
                         "finite number, e.g. 1 (real time) or 4 (four times faster)")
    return factor


def chunk_steps(period_steps: int, step_s: float, factor: float) -> list[int]:
    """Split a control period into paced chunks of whole plant steps.

    Parameters
    ----------
    period_steps : int
        Plant steps in one control period (60 for dT = 0.5 s in JSBSim's 1/120 s).
    step_s : float
        Length of one plant step, simulated seconds.
    factor : float
        Speed-up over real time.

    Returns
    -------
    list of int
        Chunk sizes summing to ``period_steps``, as equal as whole steps allow; as
        many chunks as make each about :data:`FRAME_WALL_S` of wall time, at least
        one and at most one per plant step.
    """
    period_steps = max(1, int(period_steps))
    period_wall_s = period_steps * step_s / factor
    n = min(period_steps, max(1, round(period_wall_s / FRAME_WALL_S)))
    edges = [round(j * period_steps / n) for j in range(n + 1)]
    return [b - a for a, b in zip(edges[:-1], edges[1:], strict=True)]


class Pacer:
    """Advances the plant for the flight loop, paced to ``factor`` times real time.

    Parameters
    ----------
    factor : float or None
        Speed-up over real time; None: no pacing (``advance`` is the plant's).
    clock, sleep : callable, optional
        Wall clock in seconds and the sleep function (``time.monotonic`` and
        ``time.sleep``); a Ctrl-C during the sleep raises KeyboardInterrupt as anywhere
        else in the loop.
    """

    def __init__(self, factor: float | None, clock=time.monotonic, sleep=time.sleep):
        self.factor = None if factor is None else parse_factor(factor)
        self._clock, self._sleep = clock, sleep
        self.steps = 0
        self.late_steps = 0
        self.max_late_ms = 0.0
        self._deadline = None
        self._chunks: dict[float, list[int]] = {}

    def start(self) -> None:
        """Anchor the schedule: the first control period starts now."""
        self._deadline = self._clock()

    def advance(self, plant, dt_s: float):
        """Advance the plant by one control period, sleeping to keep the pace.

        Parameters
        ----------
        plant : autopilot.core.contracts.Plant
            Its ``advance(seconds)``, in chunks of whole steps of its ``dt_s``.
        dt_s : float
            The control period (simulated seconds).

        Returns
        -------
        numpy.ndarray
            The plant's state at the end (what ``plant.advance`` returns).
        """
        if self.factor is None:
            return plant.advance(dt_s)
        if self._deadline is None:
            self.start()
        step_s = float(plant.dt_s)
        chunks = self._chunks.get(dt_s)
        if chunks is None:
            chunks = chunk_steps(round(dt_s / step_s), step_s, self.factor)
            self._chunks[dt_s] = chunks
        period_start, period_wall_s = self._deadline, dt_s / self.factor
        total, done, x, wait_s = sum(chunks), 0, None, 0.0
        for n in chunks:
            x = plant.advance(n * step_s)
            done += n
            due = period_start + period_wall_s * done / total
            wait_s = due - self._clock()
            left_s = wait_s
            while left_s > 0.0:  # a sleep may end early (a signal handled elsewhere)
                self._sleep(left_s)
                left_s = due - self._clock()
        self.steps += 1
        # the last chunk's wait is what the period's work left of dT / factor: negative
        # when it overran (a sleep's own overshoot is not lateness; the next period
        # starts at the nominal time and absorbs it)
        if wait_s < 0.0:
            self.late_steps += 1
            self.max_late_ms = max(self.max_late_ms, -wait_s * 1e3)
            self._deadline = self._clock()  # start again from here: not made up
        else:
            self._deadline = period_start + period_wall_s
        return x

    def report(self) -> dict | None:
        """The summary's ``realtime`` block; None when unpaced.

        Returns
        -------
        dict or None
            ``factor``, ``steps`` (control periods paced), ``late_steps`` (periods whose
            work took longer than dT / factor) and ``max_late_ms`` (the worst overrun).
        """
        if self.factor is None:
            return None
        return {"factor": self.factor, "steps": self.steps, "late_steps": self.late_steps,
                "max_late_ms": self.max_late_ms}
