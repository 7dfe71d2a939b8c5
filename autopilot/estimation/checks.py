"""What the controller takes the state to be: the measurement, checked against its model
(the checks of the estimate guard, :mod:`autopilot.estimation.guard`).

Each control step the estimator predicts the state from its last estimate with the
controller's own model under the control that was applied (one RK4 interval, the
rollout's arithmetic), then looks at the measurement state by state:

* a non-finite value, a jump the model cannot explain (more than ``JUMP_LIMIT``
  from the prediction) or a frozen value (bit-identical to the last sample while the
  model says the state moved) is not used: the state is flown on the prediction until
  the measurement agrees with it again (at most ``max_blind_s``, after which the
  measurement is trusted again, so a real disturbance the model missed cannot leave
  the controller blind);
* the air-data states (vt, alpha, beta), which gusts move faster than the aircraft
  can follow, are blended: prediction + ``air_data_gain`` x (measurement -
  prediction), a first-order filter with the model as its predictor (gain 1: the
  measurement as it is, the paper's).  In rough air the controller then stops
  chasing gusts it cannot beat; in calm air (gusts below ``CALM_GUSTS_MPS``) it does
  not blend: the innovation there is the model-plant mismatch (~0.01 m/s per step)
  or a state estimator's noise, and blending would only delay the state
  (:meth:`StateEstimator.blend_gain`).

The other states are used as measured.  A 13-state model (engine lag) has its 13th
state from the controller's own observer, not from here.

With the offset-free controller the prediction includes its disturbances (``bias``,
reported by the controller each step through the guard) and the innovation of every
period feeds their estimate (``disturbance``,
:class:`autopilot.estimation.disturbance.DisturbanceObserver`), unless a disturbed state
was flagged or missing.

Behind an estimator of real sensors (:mod:`autopilot.estimation`) the checks still
run: its estimate neither reads NaN, freezes nor jumps (the sensors' faults are found
in the raw streams, where they show), so they stay quiet (measured: no flag in any
flight with realistic sensors, docs/offset-free.md) and remain a guard should it ever
misbehave; the air-data filter is a choice of the controller (it does not chase
gusts) and stays too.
"""

from __future__ import annotations

import math

import numpy as np

from autopilot.core.states import ALPHA, BETA, NX, PSI, STATE_NAMES, VT, wrap_pi
from autopilot.estimation.disturbance import DISTURBED, biased_rollout

#: largest difference between a measurement and the model's 0.5 s prediction that is
#: still plausible, per state (SI, rad): several times what severity-3 turbulence and
#: the model-plant mismatch produce in one control period (measured innovations in
#: missions/tour-gusty.yaml: vt <= 2.1 m/s, alpha <= 1.6 deg, beta <= 1.9 deg,
#: h <= 0.6 m, attitude <= 1.2 deg, rates <= 6 deg/s)
JUMP_LIMIT = np.array([8.0, math.radians(8.0), math.radians(8.0), math.radians(10.0),
                       math.radians(10.0), math.radians(10.0), math.radians(40.0),
                       math.radians(40.0), math.radians(40.0), 60.0, 60.0, 15.0])
#: a frozen measurement is noticed when the model says the state moved by more than
#: this since the last sample (SI, rad: 0.01 m/s, 0.01 deg, 0.05 deg/s, 0.05 m)
FREEZE_MOTION = np.array([0.01] + [math.radians(0.01)] * 5 + [math.radians(0.05)] * 3
                         + [0.05] * 3)
AIR_DATA = (VT, ALPHA, BETA)
#: time constant of the innovations' running RMS (``StateEstimator.gusts``), s: long
#: against a gust, short against a leg
GUST_WINDOW_S = 10.0
#: airspeed gusts (m/s RMS, ``StateEstimator.gusts``) below which the air-data filter
#: does not blend (calm air: the model's mismatch, a state estimator's noise: measured
#: at most 0.03 m/s) and from which it blends fully (severity-1 turbulence: 0.14-0.16)
CALM_GUSTS_MPS, GUSTY_MPS = 0.05, 0.15
#: more states than this suspect at once (jumping or frozen) means the estimate is
#: off, not that many sensors failed together: then the measurement is taken as it is
MAX_SUSPECT = 2


class StateEstimator:
    """Sensor checks and the air-data filter in front of INL-MPC.

    Parameters
    ----------
    model : object
        The controller's model (``rollout(x0, U, dt, substeps)``), 12 or 13 states.
    dt_s : float
        The control period.
    substeps : int
        RK4 sub-steps of the prediction (the controller's rollout setting).
    air_data_gain : float
        Blending gain of vt, alpha, beta (1: measurement as is).
    checks : bool
        Whether implausible measurements are replaced by the prediction.
    max_blind_s : float
        The longest a state is flown on the prediction alone.
    disturbance : DisturbanceObserver, optional
        The offset-free controller's disturbance estimate, fed with the innovations.

    Attributes
    ----------
    bias : (nx,) array or None
        The constant the controller added to its model's derivative over the last
        period (its disturbances and the wind); the prediction uses it.
    gamma : (12, nd) array or None
        How a change of the disturbances moves their rows over one period, from the
        controller's last linearization (``autopilot.estimation.disturbance.gamma_of``).
    """

    def __init__(self, model, dt_s, substeps, air_data_gain=1.0, checks=True,
                 max_blind_s=20.0, disturbance=None):
        self.model = model
        self.dt_s = float(dt_s)
        self.substeps = int(substeps)
        self.gain = np.ones(NX)
        self.gain[list(AIR_DATA)] = float(air_data_gain)
        self.checks = bool(checks)
        self.max_blind_s = float(max_blind_s)
        self.disturbance = disturbance
        self.reset()

    def reset(self):
        """Forget the last estimate and the disturbances (a new flight)."""
        self._x = None          # last estimate, the model's state (12 or 13)
        self._raw = None        # last measurement as received
        self._blind_s = np.zeros(NX)
        self._innov_last = np.full(NX, np.nan)   # the last innovation
        self._innov_ms = np.zeros(NX)   # running mean square of its step-to-step change
        self.flags: dict[str, str] = {}
        self.bias = None
        self.gamma = None
        if self.disturbance is not None:
            self.disturbance.reset()

    @property
    def active(self) -> bool:
        """Whether the estimator does anything (a filter, checks or disturbances)."""
        return (self.checks or bool(np.any(self.gain != 1.0))
                or self.disturbance is not None)

    def update(self, x_meas, u_applied) -> np.ndarray:
        """The 12-state estimate for this step from the measurement.

        Parameters
        ----------
        x_meas : (12,) array
            The measurement (may hold NaN).
        u_applied : (4,) array
            The control held over the last period.

        Returns
        -------
        (12,) array
            The estimate; ``flags`` then names the states not used as measured and
            why (``nan``, ``jump``, ``frozen``).
        """
        x_meas = np.asarray(x_meas, dtype=float)
        self.flags = {}
        if self._x is None:
            if not np.all(np.isfinite(x_meas)):
                return x_meas   # nothing to predict from: the controller falls back
            self._raw = x_meas.copy()
            return x_meas.copy()
        pred = biased_rollout(self.model, self._x, np.asarray(u_applied, dtype=float)[None, :],
                              self.dt_s, self.substeps, self.bias)[0][-1][:NX]
        if not np.all(np.isfinite(pred)):   # nothing to compare with: as measured
            self._raw = x_meas.copy()
            return x_meas.copy()
        innov = x_meas - pred
        innov[PSI] = wrap_pi(innov[PSI]) if math.isfinite(innov[PSI]) else innov[PSI]
        seen = np.isfinite(innov)
        a = min(1.0, self.dt_s / GUST_WINDOW_S)
        # gusts: the innovation's change from one period to the next (the model's
        # mismatch changes slowly with the flight; a gust does not)
        step = innov - self._innov_last
        ok = np.isfinite(step)
        self._innov_ms[ok] += a * (step[ok] ** 2 - self._innov_ms[ok])
        self._innov_last = np.where(seen, innov, self._innov_last)
        gain = self.blend_gain()
        blended = pred + gain * np.where(np.isfinite(innov), innov, 0.0)
        est = np.where(gain == 1.0, x_meas, blended)   # gain 1: exactly as measured
        suspect = set()
        if self.checks:
            moved = np.abs(pred - self._x[:NX]) > FREEZE_MOTION
            why = {}
            for i in range(NX):
                if not math.isfinite(x_meas[i]):
                    why[i] = "nan"
                elif abs(innov[i]) > JUMP_LIMIT[i]:
                    why[i] = "jump"
                elif x_meas[i] == self._raw[i] and moved[i]:
                    why[i] = "frozen"
            if sum(w != "nan" for w in why.values()) > MAX_SUSPECT:
                # the estimate is off (a disturbance the model did not see, a restart),
                # not that many sensors at once: take the measurement as it is
                why = {i: w for i, w in why.items() if w == "nan"}
            suspect = set(why)
            for i in range(NX):
                if i in why and self._blind_s[i] < self.max_blind_s:
                    est[i] = pred[i]
                    self._blind_s[i] += self.dt_s
                    self.flags[STATE_NAMES[i]] = why[i]
                else:
                    self._blind_s[i] = 0.0
        elif not np.all(np.isfinite(x_meas)):
            est = x_meas.copy()  # unchecked: a NaN reaches the controller (fallback)
        if self.disturbance is not None and not suspect.intersection(DISTURBED):
            self.disturbance.update(innov, self.gamma, self.innovation_noise,
                                    float(self.gusts[VT]))
        self._raw = x_meas.copy()
        return est

    def blend_gain(self) -> np.ndarray:
        """The blending gain per state now: ``air_data_gain`` on vt, alpha and beta in
        gusts, 1 (the measurement as it is) in calm air.

        The gain goes from 1 at airspeed gusts of ``CALM_GUSTS_MPS`` to the setting at
        ``GUSTY_MPS`` and beyond (severity-1 turbulence).  Below it the innovations are
        the model's mismatch or a state estimator's noise, and blending them only
        delays the state: measured with realistic sensors in calm air, level at
        1000 m, the altitude the controller held wandered 0.156 m RMS with the blend
        and 0.105 m without (docs/offset-free.md); in severity-3 turbulence the blend
        still saves throttle and altitude (missions/envelope/gusty-changes.yaml:
        throttle effort 5.3 against 8.0, largest altitude deviation 11.6 against
        14.9 m).
        """
        if np.all(self.gain == 1.0):
            return self.gain
        g = float(self.gusts[VT])
        w = min(1.0, max(0.0, (g - CALM_GUSTS_MPS) / (GUSTY_MPS - CALM_GUSTS_MPS)))
        return 1.0 - w * (1.0 - self.gain)

    @property
    def innovation_noise(self) -> np.ndarray:
        """The one-period innovation's noise per state (state units): the running RMS of
        its change from period to period over sqrt(2); the disturbance fit's weights."""
        return np.sqrt(self._innov_ms / 2.0)

    @property
    def gusts(self) -> np.ndarray:
        """The gusts each state sees, state units: the running RMS of its innovation's
        change from one period to the next (the innovation being the measurement minus
        the model's one-period prediction), over sqrt(2), as for white noise.  The
        model's mismatch, which changes slowly with the flight, stays out of it."""
        return np.sqrt(self._innov_ms / 2.0)

    def forget(self):
        """Take the next measurement as it is (no prediction to check it against)."""
        self._x = None

    def state(self):
        """What ``update`` depends on, for ``restore`` (INLMPC.prepare)."""
        copy = lambda a: None if a is None else np.array(a, copy=True)  # noqa: E731
        d = None if self.disturbance is None else self.disturbance.d.copy()
        return (copy(self._x), copy(self._raw), self._blind_s.copy(), self._innov_last.copy(),
                self._innov_ms.copy(), copy(self.bias), copy(self.gamma), d)

    def restore(self, saved):
        """Go back to a ``state()``."""
        (self._x, self._raw, self._blind_s, self._innov_last, self._innov_ms, self.bias,
         self.gamma, d) = saved
        if d is not None:
            self.disturbance.d = d

    def accept(self, x_model):
        """Record the model-state estimate the controller used (the next prediction's start)."""
        self._x = np.asarray(x_model, dtype=float).copy()
