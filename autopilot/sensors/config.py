"""What the sensors are like: the ``ideal`` and ``realistic`` presets and their keys.

A mission's ``sensors:`` value is ``ideal`` (the truth, exactly: the flights before
docs/sensors.md), ``realistic`` (the figures below; a mission without the key flies these) or
a mapping that overrides any figure of the ``realistic`` preset, e.g. ``sensors:
{gps_latency_s: 0.2, mag_noise_deg: 1}``, and may give the noise's ``seed``.
:func:`sensor_setting` validates it into a :class:`SensorConfig` and the seed
(:func:`sensor_config` the figures alone); every mistake is one line naming the key
and what is allowed (``autopilot.core.errors.AutopilotError``).

Where the figures come from (docs/sensors.md, "The figures"): the noise of PX4's
sensor simulation (accelerometer 0.1 m/s^2 and gyro 0.01 rad/s per axis, PX4
src/modules/simulation/simulator_sih/sih.cpp; airspeed 0.2 m/s; GPS position
noise as a first-order Gauss-Markov process as in PX4
src/modules/simulation/sensor_gps_sim/SensorGpsSim.cpp, with 0.8 m as its
stationary RMS, vertical x1.5 as there) and the rates and latency.  The bias
random walks and the drift are ours (consumer MEMS grade), given as the 1-sigma
reached after 10 minutes.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from autopilot.core.yamldoc import Checker, kind, names, show

#: per key: (realistic value, lowest allowed, highest allowed, unit in words, meaning)
FIGURES = {
    "imu_rate_hz": (100.0, 10.0, 120.0, "Hz", "IMU sample rate (gyro and accelerometer)"),
    "gyro_noise_rps": (0.01, 0.0, 1.0, "rad/s", "gyro white noise, 1-sigma per sample "
                       "and axis"),
    "gyro_bias_rps": (0.0, 0.0, 0.1, "rad/s", "gyro turn-on bias, 1-sigma per axis "
                      "(0: learned before the flight)"),
    "gyro_bias_10min_rps": (3e-4, 0.0, 0.1, "rad/s", "gyro bias random walk: its "
                            "1-sigma after 600 s"),
    "accel_noise_mps2": (0.1, 0.0, 10.0, "m/s^2", "accelerometer white noise, 1-sigma "
                         "per sample and axis"),
    "accel_bias_mps2": (0.0, 0.0, 1.0, "m/s^2", "accelerometer turn-on bias, 1-sigma "
                        "per axis (0: learned before the flight)"),
    "accel_bias_10min_mps2": (0.005, 0.0, 1.0, "m/s^2", "accelerometer bias random "
                              "walk: its 1-sigma after 600 s"),
    "gps_rate_hz": (5.0, 0.2, 20.0, "Hz", "GPS fix rate"),
    "gps_latency_s": (0.1, 0.0, 0.5, "s", "GPS latency: a fix describes the aircraft "
                      "this long before it arrives"),
    "gps_pos_noise_m": (0.8, 0.0, 100.0, "m", "GPS horizontal position error, "
                        "stationary 1-sigma of its Gauss-Markov process, per axis"),
    "gps_alt_noise_m": (1.2, 0.0, 100.0, "m", "GPS altitude error, stationary 1-sigma "
                        "of its Gauss-Markov process"),
    "gps_pos_tau_s": (30.0, 0.1, 3600.0, "s", "correlation time of the GPS position "
                      "error"),
    "gps_vel_noise_mps": (0.1, 0.0, 10.0, "m/s", "GPS velocity white noise, 1-sigma per "
                          "axis"),
    "baro_rate_hz": (20.0, 0.2, 120.0, "Hz", "barometric altimeter sample rate"),
    "baro_noise_m": (0.1, 0.0, 100.0, "m", "barometric altitude white noise, 1-sigma"),
    "baro_drift_10min_m": (0.5, 0.0, 100.0, "m", "barometric drift (random walk): its "
                           "1-sigma after 600 s"),
    "pitot_rate_hz": (20.0, 0.2, 120.0, "Hz", "airspeed (pitot) sample rate"),
    "pitot_noise_mps": (0.2, 0.0, 10.0, "m/s", "airspeed white noise, 1-sigma"),
    "mag_rate_hz": (20.0, 0.2, 120.0, "Hz", "magnetometer heading sample rate"),
    "mag_noise_deg": (0.5, 0.0, 30.0, "deg", "magnetometer heading white noise, "
                      "1-sigma"),
}
PRESETS = ("ideal", "realistic")
#: the key of a ``sensors:`` mapping that seeds the noise (not a figure)
SEED_KEY = "seed"
#: seeds a mission accepts, as ``--seed`` does
MAX_SEED = 2**31 - 1
#: the 10-minute figures are random walks: sigma(t) = figure * sqrt(t / 600 s)
WALK_REFERENCE_S = 600.0


@dataclass(frozen=True)
class SensorConfig:
    """The sensor figures of one flight (see :data:`FIGURES` for every field).

    Attributes
    ----------
    ideal : bool
        True: no sensor model at all, the truth passes through.
    imu_rate_hz, gyro_noise_rps, ... : float
        The figures of :data:`FIGURES`, in the units their names carry.
    """

    ideal: bool = False
    imu_rate_hz: float = FIGURES["imu_rate_hz"][0]
    gyro_noise_rps: float = FIGURES["gyro_noise_rps"][0]
    gyro_bias_rps: float = FIGURES["gyro_bias_rps"][0]
    gyro_bias_10min_rps: float = FIGURES["gyro_bias_10min_rps"][0]
    accel_noise_mps2: float = FIGURES["accel_noise_mps2"][0]
    accel_bias_mps2: float = FIGURES["accel_bias_mps2"][0]
    accel_bias_10min_mps2: float = FIGURES["accel_bias_10min_mps2"][0]
    gps_rate_hz: float = FIGURES["gps_rate_hz"][0]
    gps_latency_s: float = FIGURES["gps_latency_s"][0]
    gps_pos_noise_m: float = FIGURES["gps_pos_noise_m"][0]
    gps_alt_noise_m: float = FIGURES["gps_alt_noise_m"][0]
    gps_pos_tau_s: float = FIGURES["gps_pos_tau_s"][0]
    gps_vel_noise_mps: float = FIGURES["gps_vel_noise_mps"][0]
    baro_rate_hz: float = FIGURES["baro_rate_hz"][0]
    baro_noise_m: float = FIGURES["baro_noise_m"][0]
    baro_drift_10min_m: float = FIGURES["baro_drift_10min_m"][0]
    pitot_rate_hz: float = FIGURES["pitot_rate_hz"][0]
    pitot_noise_mps: float = FIGURES["pitot_noise_mps"][0]
    mag_rate_hz: float = FIGURES["mag_rate_hz"][0]
    mag_noise_deg: float = FIGURES["mag_noise_deg"][0]

    @property
    def name(self) -> str:
        """``ideal``, ``realistic`` or ``custom`` (a mapping changed a figure)."""
        if self.ideal:
            return "ideal"
        return "realistic" if self == SensorConfig() else "custom"

    def overrides(self) -> dict:
        """The figures that differ from the ``realistic`` preset (for a summary)."""
        base = SensorConfig()
        return {k: getattr(self, k) for k in FIGURES if getattr(self, k) != getattr(base, k)}

    @staticmethod
    def walk_density(figure_10min: float) -> float:
        """The random walk's density (unit per sqrt(s)) from its 10-minute 1-sigma."""
        return float(figure_10min) / math.sqrt(WALK_REFERENCE_S)


IDEAL = SensorConfig(ideal=True)
REALISTIC = SensorConfig()


def sensor_config(value, shown: str = "mission", keypath: str = "sensors") -> SensorConfig:
    """Validate a ``sensors:`` value into a :class:`SensorConfig`.

    Parameters
    ----------
    value : str or dict or SensorConfig or None
        ``"ideal"``, ``"realistic"``, a mapping of :data:`FIGURES` keys to numbers
        (overriding the realistic preset), or a SensorConfig (returned as it is).
        None means ``realistic`` (a mission without a ``sensors:`` key).
    shown : str
        The file as the user named it, first in every error.
    keypath : str
        Where the value sits in the file.

    Returns
    -------
    SensorConfig

    Raises
    ------
    autopilot.core.errors.AutopilotError
        One line ``<file>: sensors.<key>: <what is wrong>; allowed: ...``.
    """
    if isinstance(value, SensorConfig):
        return value
    if value == "ideal":
        return IDEAL
    if value is None or value == "realistic":
        return REALISTIC
    c = Checker(shown)
    if isinstance(value, str):
        c.fail(keypath, f"{show(value)} is not a preset; allowed: {names(PRESETS)} or a "
               "mapping of figures overriding realistic")
    if not isinstance(value, dict):
        c.fail(keypath, f"is {kind(value)}; allowed: {names(PRESETS)} or a mapping of "
               "figures overriding realistic")
    c.mapping(value, keypath, (), tuple(FIGURES))
    fields = {}
    for key, raw in value.items():
        _, lo, hi, unit, _ = FIGURES[key]
        fields[key] = c.number(raw, f"{keypath}.{key}", lo, hi, unit)
    return dataclasses.replace(REALISTIC, **fields)


def sensor_setting(value, shown: str = "mission",
                   keypath: str = "sensors") -> tuple[SensorConfig, int | None]:
    """A mission's ``sensors:`` value: the figures and the seed it gives (or None).

    Parameters
    ----------
    value : str or dict or None
        As :func:`sensor_config`; a mapping may also hold ``seed`` (an integer 0 to
        2**31 - 1), which seeds the sensors' noise (``--seed`` overrides it).
    shown, keypath : str
        As :func:`sensor_config`.

    Returns
    -------
    (SensorConfig, int or None)

    Raises
    ------
    autopilot.core.errors.AutopilotError
        One line naming the key, as :func:`sensor_config`.
    """
    seed = None
    if isinstance(value, dict):
        c = Checker(shown)
        c.mapping(value, keypath, (), (*FIGURES, SEED_KEY))
        if SEED_KEY in value:
            value = dict(value)
            seed = c.integer(value.pop(SEED_KEY), f"{keypath}.{SEED_KEY}", 0, MAX_SEED)
    return sensor_config(value, shown, keypath), seed


def describe_figures() -> list[str]:
    """One line per key (for docs and ``--help`` texts): name, realistic value, range."""
    out = []
    for key, (value, lo, hi, unit, meaning) in FIGURES.items():
        out.append(f"{key}: {value:g} {unit} ({meaning}; {lo:g} to {hi:g})")
    return out


__all__ = ["FIGURES", "IDEAL", "MAX_SEED", "PRESETS", "REALISTIC", "SEED_KEY", "SensorConfig",
           "describe_figures", "sensor_config", "sensor_setting"]
