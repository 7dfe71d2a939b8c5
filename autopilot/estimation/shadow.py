"""Sensors and an estimator run alongside a flight, open loop: estimate against truth.

:class:`ShadowPlant` wraps a plant for ``autopilot.flight.fly``: the flight goes
exactly as it would (the controller still sees the plant's own ``measure()``), and
every control period the wrapper steps JSBSim step by step, hands the truth trace
to a :class:`autopilot.sensors.SensorSuite` and the measurements to an
:class:`autopilot.estimation.Estimator`, and keeps the estimate beside the truth.
That is how the estimator is judged before the flight loop flies on it,
and what ``tools/estimator_figures.py`` and the tests use.

Before the flight's clock starts the estimator gets ``preroll_s`` of steady
flight at the trimmed state (:func:`autopilot.sensors.truth.steady_history`): a
real aircraft's EKF has run since before take-off, so the flight starts aligned.
"""

from __future__ import annotations

import numpy as np

from autopilot.core.states import PSI, wrap_pi
from autopilot.sensors.truth import advance_traced, read_truth, steady_history


class ShadowPlant:
    """A plant that also runs sensors and an estimator on its own truth.

    Parameters
    ----------
    plant : autopilot.plant.JSBSimPlant
        Every attribute not defined here is the plant's.
    suite : autopilot.sensors.SensorSuite
    estimator : autopilot.estimation.Estimator
    preroll_s : float
        Seconds of steady flight the estimator sees before t = 0 (0: none; it then
        aligns on the first period).

    Attributes
    ----------
    rows : list of dict
        One per control period: ``t_s``, ``x_true``, ``x_est``, ``wind_true``,
        ``wind_est``, ``flags`` (the estimate's), ``since``, ``p_diag`` and the whole
        ``estimate``.
    """

    def __init__(self, plant, suite, estimator, preroll_s: float = 10.0):
        self._plant = plant
        self.suite = suite
        self.estimator = estimator
        self.preroll_s = float(preroll_s)
        self.rows: list[dict] = []

    def __getattr__(self, name):
        return getattr(self._plant, name)

    def reset(self, **kwargs):
        """``plant.reset`` and a fresh suite and estimator (with the pre-roll)."""
        x = self._plant.reset(**kwargs)
        self.suite.reset()
        self.estimator.reset()
        self.rows = []
        if self.preroll_s > 0:
            rec = read_truth(self._plant)
            m = self.suite.observe(steady_history(rec, self.preroll_s, self._plant.dt_s))
            self.estimator.update(m, self._plant.commanded())
        return x

    def advance(self, seconds: float, u=None):
        """``plant.advance``, with the sensors and the estimator run on the trace."""
        trace = advance_traced(self._plant, seconds, u)
        m = self.suite.observe(trace)
        est = self.estimator.update(m, self._plant.commanded())
        self.rows.append({"t_s": float(trace["t_s"][-1]), "x_true": trace["x"][-1].copy(),
                          "x_est": est.x, "wind_true": trace["wind_ned_mps"][-1].copy(),
                          "wind_est": est.wind_ned_mps, "flags": dict(est.flags),
                          "since": dict(est.flagged_since_s), "p_diag": est.p_diag,
                          "estimate": est})
        return trace["x"][-1].copy()

    # ------------------------------------------------------------------ figures
    def errors(self) -> dict:
        """Estimate minus truth over the flight: ``t_s`` (n,), ``x`` (n, 12, psi
        wrapped to (-pi, pi]), ``wind`` (n, 3)."""
        t = np.array([r["t_s"] for r in self.rows])
        dx = np.array([r["x_est"] - r["x_true"] for r in self.rows]).reshape(-1, 12)
        dx[:, PSI] = wrap_pi(dx[:, PSI])
        dw = np.array([r["wind_est"] - r["wind_true"] for r in self.rows]).reshape(-1, 3)
        return {"t_s": t, "x": dx, "wind": dw}


__all__ = ["ShadowPlant"]
