"""The sensor suite: what the aircraft's sensors make of one control period's truth.

``SensorSuite(config, seed).observe(trace) -> Measurements`` once per control
period, ``trace`` being that period's truth records (:mod:`autopilot.sensors.truth`,
the first record the one the previous period ended on).  Every sensor samples at
its own rate at the times ``n / rate_hz`` (n whole) inside the period, excluding
its start: on the 120 Hz truth grid for the 20 Hz and 5 Hz sensors (every 6th and
24th step), linearly interpolated between the two neighbouring records for the
100 Hz IMU (1/100 s is not a multiple of 1/120 s).

Streams (numpy structured arrays, one row per sample, in time order):

``imu`` (:data:`IMU_DTYPE`)
    ``gyro_rps`` (3): body rates relative to inertial space + bias + white noise;
    ``accel_mps2`` (3): specific force at the CG + bias + white noise.  Each bias is
    its turn-on value plus a random walk.
``gps`` (:data:`GPS_DTYPE`)
    ``t_s`` the time the fix describes, ``t_arrival_s = t_s + gps_latency_s`` when
    it is delivered (a period's stream holds the fixes delivered in it);
    ``pos_m`` (3): xN, yE, h, each plus a first-order Gauss-Markov error (PX4's
    GPS simulation); ``vel_ned_mps`` (3): ground velocity plus white noise.
``baro``, ``pitot``, ``mag`` (:data:`SCALAR_DTYPE`)
    ``value``: barometric altitude h + drift (random walk) + noise, m; true
    airspeed + noise, m/s; heading psi + noise, rad in [0, 2 pi).

The random numbers come from one ``numpy.random.Generator`` per sensor, spawned
from the seed, so the same seed gives the same streams and one sensor's settings
do not move another's noise.  ``ideal`` draws nothing: its measurements carry the
truth (``exact_x``, ``exact_wind_ned_mps``) and the estimator passes it through.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from autopilot.core.states import PSI, VT, XN, H, wrap_2pi
from autopilot.sensors.config import SensorConfig, sensor_config
from autopilot.sensors.faults import SensorFault, state_index
from autopilot.sensors.ideal import IdealSensors

IMU_DTYPE = np.dtype([("t_s", np.float64), ("gyro_rps", np.float64, (3,)),
                      ("accel_mps2", np.float64, (3,))])
GPS_DTYPE = np.dtype([("t_s", np.float64), ("t_arrival_s", np.float64),
                      ("pos_m", np.float64, (3,)), ("vel_ned_mps", np.float64, (3,))])
SCALAR_DTYPE = np.dtype([("t_s", np.float64), ("value", np.float64)])
#: the streams a suite produces, in the order of their random generators
STREAMS = ("imu", "gps", "baro", "pitot", "mag")
#: times are compared to this (s): JSBSim's clock sums 1/120 s steps
_T_EPS = 1e-7


@dataclass(frozen=True)
class Measurements:
    """What the sensors delivered over one control period.

    Attributes
    ----------
    t_s : float
        The end of the period (now).
    imu, gps, baro, pitot, mag : numpy.ndarray
        The streams (module docstring); empty for ``ideal``.
    exact_x : numpy.ndarray or None
        ``ideal`` only: the true 12-state at ``t_s`` (with the faults of states a
        sensor measures applied as the ``measure()`` does).
    exact_wind_ned_mps : numpy.ndarray or None
        ``ideal`` only: the true wind at ``t_s``.
    """

    t_s: float
    imu: np.ndarray
    gps: np.ndarray
    baro: np.ndarray
    pitot: np.ndarray
    mag: np.ndarray
    exact_x: np.ndarray | None = None
    exact_wind_ned_mps: np.ndarray | None = None

    @property
    def ideal(self) -> bool:
        """Whether these are the truth itself."""
        return self.exact_x is not None


def sample_times(t_start: float, t_end: float, rate_hz: float) -> np.ndarray:
    """The times n / rate_hz (n whole) in (t_start, t_end], to the clock's rounding."""
    n0 = math.floor(t_start * rate_hz + _T_EPS) + 1
    n1 = math.floor(t_end * rate_hz + _T_EPS)
    return np.arange(n0, n1 + 1, dtype=np.float64) / rate_hz


def interpolate(trace_t: np.ndarray, values: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Values (rows over ``trace_t``) linearly interpolated at the times ``t``.

    A time on a record (within 1e-6 of the spacing) takes that record's value exactly
    (the 20 Hz and 5 Hz sensors on the 120 Hz grid: a plain lookup).
    """
    j = trace_t.searchsorted(t - _T_EPS)
    np.maximum(j, 1, out=j)
    np.minimum(j, len(trace_t) - 1, out=j)
    t_lo = trace_t[j - 1]
    w = (t - t_lo) / (trace_t[j] - t_lo)
    on_hi = np.abs(w - 1.0) < 1e-6
    if on_hi.all():
        return values[j]
    w[on_hi] = 1.0
    w[np.abs(w) < 1e-6] = 0.0
    w = w.reshape((-1,) + (1,) * (values.ndim - 1))
    return values[j - 1] * (1.0 - w) + values[j] * w


#: the columns of a period's truth the sensors sample (:class:`_Sampler`)
_C_GYRO, _C_ACCEL, _C_POS, _C_VEL = slice(0, 3), slice(3, 6), slice(6, 9), slice(9, 12)
_C_H, _C_VT, _C_PSI = 8, 12, 13


def _unwrapped(psi: np.ndarray) -> np.ndarray:
    """A heading trace made continuous (numpy's ``unwrap`` for jumps past pi, cheaper)."""
    d = np.diff(psi)
    jump = np.abs(d) >= math.pi
    if not jump.any():
        return psi
    out = psi.copy()
    out[1:] -= np.cumsum(np.where(jump, 2.0 * math.pi * np.round(d / (2.0 * math.pi)), 0.0))
    return out


class _Sampler:
    """One period's truth as a matrix of the sampled quantities, interpolated once per
    sample rate (the sensors sharing a rate share the work)."""

    def __init__(self, trace, t, t0, t1):
        x = trace["x"]
        v = np.empty((len(t), 14))
        v[:, _C_GYRO] = trace["omega_body_rps"]
        v[:, _C_ACCEL] = trace["f_body_mps2"]
        v[:, _C_POS] = x[:, XN:H + 1]
        v[:, _C_VEL] = trace["v_ned_mps"]
        v[:, _C_VT] = x[:, VT]
        v[:, _C_PSI] = _unwrapped(x[:, PSI])
        self.values, self.t, self.t0, self.t1 = v, t, t0, t1
        self._done: dict[float, tuple] = {}

    def __call__(self, rate_hz: float):
        """(sample times, rows of the quantities at them) of one rate."""
        got = self._done.get(rate_hz)
        if got is None:
            ts = sample_times(self.t0, self.t1, rate_hz)
            got = self._done[rate_hz] = (ts, interpolate(self.t, self.values, ts))
        return got


class SensorSuite:
    """The aircraft's sensors, seeded; ``observe`` once per control period.

    Parameters
    ----------
    config : str or dict or SensorConfig
        ``"ideal"``, ``"realistic"`` or a mapping overriding realistic figures
        (:func:`autopilot.sensors.config.sensor_config`).
    seed : int
        Seeds one numpy Generator per sensor (``numpy.random.SeedSequence``).
    faults : sequence of SensorFault, optional
        Applied at the samples' own times (:mod:`autopilot.sensors.faults`).

    Attributes
    ----------
    config : SensorConfig
    """

    def __init__(self, config="realistic", seed: int = 0, faults=()):
        self.config: SensorConfig = sensor_config(config)
        self.seed = int(seed)
        self.faults: tuple[SensorFault, ...] = tuple(faults)
        self.reset()

    def reset(self) -> None:
        """Start again from the seed: new biases, noise states and no samples yet."""
        c = self.config
        seqs = np.random.SeedSequence(self.seed).spawn(len(STREAMS))
        self._rng = {n: np.random.default_rng(s) for n, s in zip(STREAMS, seqs, strict=True)}
        imu = self._rng["imu"]
        self._gyro_bias = imu.normal(0.0, 1.0, 3) * c.gyro_bias_rps
        self._accel_bias = imu.normal(0.0, 1.0, 3) * c.accel_bias_mps2
        gps = self._rng["gps"]  # stationary start of the Gauss-Markov error
        self._gps_err = gps.normal(0.0, 1.0, 3) * np.array(
            [c.gps_pos_noise_m, c.gps_pos_noise_m, c.gps_alt_noise_m])
        self._baro_drift = 0.0
        self._gps_queue = np.zeros(0, dtype=GPS_DTYPE)
        self._frozen: dict[tuple, np.ndarray] = {}   # (fault, field) -> the stuck reading
        self._t_last: float | None = None
        self._ideal_faults = IdealSensors()
        self._ideal_started: set[int] = set()

    # ------------------------------------------------------------------ one period
    def observe(self, trace: np.ndarray) -> Measurements:
        """The measurements of one control period.

        Parameters
        ----------
        trace : numpy.ndarray
            Truth records (:data:`autopilot.plant.truth.TRUTH_DTYPE`) in time order,
            at least two; samples fall in (first t_s, last t_s].

        Returns
        -------
        Measurements
        """
        t = np.asarray(trace["t_s"], dtype=float)
        t0, t1 = float(t[0]), float(t[-1])
        if self._t_last is not None:
            t0 = max(t0, self._t_last)   # never sample an instant twice
        self._t_last = t1
        if self.config.ideal:
            return self._observe_ideal(trace, t1)
        c = self.config
        at = _Sampler(trace, t, t0, t1)
        imu = self._imu(*at(c.imu_rate_hz))
        self._gps_fixes(*at(c.gps_rate_hz))
        arrived = self._gps_queue["t_arrival_s"] <= t1 + _T_EPS
        gps, self._gps_queue = self._gps_queue[arrived], self._gps_queue[~arrived]
        baro = self._baro(*at(c.baro_rate_hz))
        ts, rows = at(c.pitot_rate_hz)
        pitot = self._scalar("pitot", rows[:, _C_VT], ts, c.pitot_noise_mps)
        ts, rows = at(c.mag_rate_hz)
        mag = self._scalar("mag", rows[:, _C_PSI], ts, math.radians(c.mag_noise_deg))
        mag["value"] = wrap_2pi(mag["value"])
        return Measurements(t1, imu, gps, baro, pitot, mag)

    def _observe_ideal(self, trace, t1) -> Measurements:
        """The truth at the period's end, with the faults of measured states applied."""
        x = np.array(trace["x"][-1], dtype=float)
        for k, f in enumerate(self.faults):
            i = state_index(f)
            states = [i] if i is not None else ([XN, XN + 1] if f.sensor == "gps" else [])
            if f.mode == "lost" or not states:
                continue
            on, started = bool(f.active(t1)), k in self._ideal_started
            if on and not started:
                for j in states:
                    self._ideal_faults.fail(j, f.mode, f.value, x)
                self._ideal_started.add(k)
            elif started and not on:
                for j in states:
                    self._ideal_faults.repair(j)
                self._ideal_started.discard(k)
        empty = np.zeros(0, dtype=SCALAR_DTYPE)
        return Measurements(t1, np.zeros(0, dtype=IMU_DTYPE), np.zeros(0, dtype=GPS_DTYPE),
                            empty, empty, empty, exact_x=self._ideal_faults.observe(x),
                            exact_wind_ned_mps=np.array(trace["wind_ned_mps"][-1], dtype=float))

    # ------------------------------------------------------------------ streams
    def _imu(self, ts, rows) -> np.ndarray:
        c, rng, n = self.config, self._rng["imu"], len(ts)
        out = np.zeros(n, dtype=IMU_DTYPE)
        out["t_s"] = ts
        if n == 0:
            return out
        dt = 1.0 / c.imu_rate_hz
        for field, truth, bias, noise, walk in (
                ("gyro_rps", rows[:, _C_GYRO], "_gyro_bias", c.gyro_noise_rps,
                 c.gyro_bias_10min_rps),
                ("accel_mps2", rows[:, _C_ACCEL], "_accel_bias", c.accel_noise_mps2,
                 c.accel_bias_10min_mps2)):
            steps = rng.normal(0.0, 1.0, (n, 3)) * (SensorConfig.walk_density(walk)
                                                    * math.sqrt(dt))
            b = getattr(self, bias) + np.cumsum(steps, axis=0)
            setattr(self, bias, b[-1].copy())
            out[field] = truth + b + rng.normal(0.0, 1.0, (n, 3)) * noise
        self._apply_faults(out, ("gyro", "gyro_rps", True), ("accel", "accel_mps2", True))
        return out

    def _gps_fixes(self, ts, rows) -> None:
        c, rng, n = self.config, self._rng["gps"], len(ts)
        if n == 0:
            return
        fixes = np.zeros(n, dtype=GPS_DTYPE)
        fixes["t_s"] = ts
        fixes["t_arrival_s"] = ts + c.gps_latency_s
        sigma = np.array([c.gps_pos_noise_m, c.gps_pos_noise_m, c.gps_alt_noise_m])
        a = math.exp(-1.0 / (c.gps_rate_hz * c.gps_pos_tau_s))
        b = sigma * math.sqrt(1.0 - a * a)
        steps = rng.normal(0.0, 1.0, (n, 3)) * b
        err = np.empty((n, 3))
        e = self._gps_err
        for k in range(n):   # first-order Gauss-Markov, one step per fix
            e = a * e + steps[k]
            err[k] = e
        self._gps_err = e
        fixes["pos_m"] = rows[:, _C_POS] + err
        fixes["vel_ned_mps"] = (rows[:, _C_VEL]
                                + rng.normal(0.0, 1.0, (n, 3)) * c.gps_vel_noise_mps)
        self._apply_faults(fixes, ("gps", "pos_m", True), ("gps", "vel_ned_mps", False))
        fixes = fixes[~self._lost("gps", ts)]
        self._gps_queue = np.concatenate([self._gps_queue, fixes])

    def _baro(self, ts, rows) -> np.ndarray:
        c, rng = self.config, self._rng["baro"]
        dt = 1.0 / c.baro_rate_hz
        steps = rng.normal(0.0, 1.0, len(ts)) * (SensorConfig.walk_density(
            c.baro_drift_10min_m) * math.sqrt(dt))
        drift = self._baro_drift + np.cumsum(steps)
        if len(ts):
            self._baro_drift = float(drift[-1])
        return self._scalar("baro", rows[:, _C_H], ts, c.baro_noise_m, offset=drift)

    def _scalar(self, name, truth, ts, noise, offset=0.0) -> np.ndarray:
        out = np.zeros(len(ts), dtype=SCALAR_DTYPE)
        out["t_s"] = ts
        out["value"] = (truth + offset
                        + self._rng[name].normal(0.0, 1.0, len(ts)) * noise)
        self._apply_faults(out, (name, "value", True))
        return out[~self._lost(name, ts)]

    # ------------------------------------------------------------------ faults
    def _lost(self, sensor: str, ts) -> np.ndarray:
        lost = np.zeros(len(ts), dtype=bool)
        for f in self.faults:
            if f.sensor == sensor and f.mode == "lost":
                lost |= f.active(ts)
        return lost

    def _apply_faults(self, out, *targets) -> None:
        """nan, freeze and bias faults on the fields of ``out``, in place.

        ``targets`` are (sensor, field, takes_bias): a GPS position bias leaves the
        GPS velocity alone.
        """
        ts = out["t_s"]
        for k, f in enumerate(self.faults):
            if f.mode == "lost":
                continue
            for sensor, field, takes_bias in targets:
                if f.sensor != sensor or (f.mode == "bias" and not takes_bias):
                    continue
                on = f.active(ts)
                if not on.any():
                    continue
                col = out[field]   # a view: writes go into out
                idx = (on,) if col.ndim == 1 or f.axis is None else (on, f.axis)
                if f.mode == "nan":
                    col[idx] = np.nan
                elif f.mode == "bias":
                    col[idx] += f.value
                else:   # freeze: stuck at the reading of the first faulty sample
                    key = (k, field)
                    if key not in self._frozen:
                        first = (int(np.argmax(on)),) + idx[1:]
                        self._frozen[key] = np.array(col[first], dtype=float)
                    col[idx] = self._frozen[key]


__all__ = ["GPS_DTYPE", "IMU_DTYPE", "Measurements", "SCALAR_DTYPE", "STREAMS",
           "SensorSuite", "interpolate", "sample_times"]
