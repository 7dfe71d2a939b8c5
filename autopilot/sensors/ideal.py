"""Ideal sensors: every state measured exactly, each of which may fail.

The ``ideal`` sensor suite: pure arithmetic on the 12-state vector, ``read(x)`` is x
itself unless a sensor has failed (``nan``, ``freeze``, ``bias``).
"""

from __future__ import annotations

import math

import numpy as np

from autopilot.core.states import NX, PSI, wrap_2pi

SENSOR_MODES = ("nan", "freeze", "bias")


class IdealSensors:
    """Exact sensors of every state, which may fail (``nan``, ``freeze``, ``bias``).

    Pure arithmetic on the 12-state vector: ``read(x)`` is x itself unless a sensor
    has failed.
    """

    def __init__(self):
        self._faults: dict[int, tuple[str, float]] = {}

    def fail(self, i: int, mode: str, value: float | None = None, x_now=None) -> None:
        """Fail the sensor of state ``i``.

        Parameters
        ----------
        i : int
            State index (``autopilot.core.states``).
        mode : str
            ``"nan"`` (no reading), ``"freeze"`` (stuck at its value now) or ``"bias"``
            (the truth plus ``value``).
        value : float, optional
            The bias in state units (SI, radians).
        x_now : (12,) array, optional
            The true state now: where a frozen sensor stays.  Without it the sensor
            freezes at its next reading (the truth it reads first from now on).
        """
        if mode == "nan":
            self._faults[int(i)] = ("nan", math.nan)
        elif mode == "freeze":
            at = None if x_now is None else float(np.asarray(x_now, dtype=float)[i])
            self._faults[int(i)] = ("freeze", at)
        elif mode == "bias":
            self._faults[int(i)] = ("bias", float(value))
        else:
            raise ValueError(f"sensor mode {mode!r}: allowed {', '.join(SENSOR_MODES)}")

    def repair(self, i: int | None = None) -> None:
        """The sensor of state ``i`` (every sensor when None) reads the truth again."""
        if i is None:
            self._faults.clear()
        else:
            self._faults.pop(int(i), None)

    def failed(self) -> dict:
        """State index -> (mode, value) of every failed sensor."""
        return dict(self._faults)

    def read(self, x) -> np.ndarray:
        """The reading of the true state ``x`` (a copy; x is not changed)."""
        out = np.array(x, dtype=float).reshape(NX)
        for i, (mode, value) in self._faults.items():
            if mode == "freeze" and value is None:   # frozen at this first reading
                self._faults[i] = (mode, value := float(out[i]))
            if mode == "bias":
                out[i] += value
                if i == PSI:
                    out[i] = wrap_2pi(out[i])
            else:
                out[i] = value
        return out
