"""Sensor faults on the real sensors: what the fault entries do to a suite.

A :class:`SensorFault` names a sensor, a mode and a time window.  Two ways to get one:

* :func:`from_state_fault` maps the entries (``{kind: sensor, state: vt_mps,
  mode: nan|freeze|bias, value}``, :class:`autopilot.mission.faultfile.Fault`) onto the sensor
  that measures the state: vt -> pitot, psi -> magnetometer, h -> barometer,
  p/q/r -> that gyro axis, xN/yE -> that GPS position axis.  alpha, beta, phi and
  theta have no sensor of their own (the estimator makes them), so with real
  sensors such an entry is refused (one line);
* :func:`parse_sensor_fault` reads the proposed form that names the sensor itself::

      - {at_s: 30, kind: sensor, sensor: gps, mode: lost, for_s: 60}
      - {at_s: 40, kind: sensor, sensor: pitot, mode: freeze}
      - {at_s: 20, kind: sensor, sensor: mag, mode: bias, value: 10}      # deg
      - {at_s: 50, kind: sensor, sensor: gyro, axis: r_dps, mode: bias, value: 0.5}

  Modes: ``lost`` (no samples at all: a GPS without a fix, a dead sensor), ``nan``
  (samples that read NaN), ``freeze`` (stuck at the reading it gave at ``at_s``),
  ``bias`` (the reading plus ``value``, in the sensor's unit).

The suite applies them sample by sample at the samples' own times
(:meth:`SensorFault.active`); the estimator is never told.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from autopilot.core.errors import AutopilotError
from autopilot.core.states import STATE_INDEX, STATE_USER_UNIT, from_user_units
from autopilot.core.yamldoc import Checker, fmt, kind, names, show

#: the sensors a fault can name, with the unit of a bias in a file and the modes
SENSOR_UNITS = {"gps": "m", "pitot": "m/s", "baro": "m", "mag": "deg", "gyro": "deg/s",
                "accel": "m/s^2"}
FAULT_MODES = ("lost", "nan", "freeze", "bias")
#: per sensor: the modes allowed (an IMU that is lost leaves nothing to fly on)
SENSOR_MODES = {"gps": FAULT_MODES, "pitot": FAULT_MODES, "baro": FAULT_MODES,
                "mag": FAULT_MODES, "gyro": ("nan", "freeze", "bias"),
                "accel": ("nan", "freeze", "bias")}
#: axes a fault may name (``axis:``), per sensor: key in the file -> component
SENSOR_AXES = {"gps": {"xN_m": 0, "yE_m": 1, "h_m": 2},
               "gyro": {"p_dps": 0, "q_dps": 1, "r_dps": 2},
               "accel": {"x_mps2": 0, "y_mps2": 1, "z_mps2": 2}}
#: the state keys -> (sensor, axis): the sensor that measures that state
STATE_SENSOR = {"vt": ("pitot", None), "psi": ("mag", None), "h": ("baro", None),
                "p": ("gyro", 0), "q": ("gyro", 1), "r": ("gyro", 2),
                "xN": ("gps", 0), "yE": ("gps", 1)}
#: the largest bias, per sensor, in its file unit
BIAS_LIMITS = {"gps": 1000.0, "pitot": 100.0, "baro": 10000.0, "mag": 180.0,
               "gyro": 360.0, "accel": 100.0}


@dataclass(frozen=True)
class SensorFault:
    """One fault of a real sensor (SI units, radians).

    Attributes
    ----------
    sensor : str
        ``gps``, ``pitot``, ``baro``, ``mag``, ``gyro`` or ``accel``.
    mode : str
        ``lost``, ``nan``, ``freeze`` or ``bias``.
    at_s : float
        When it starts (a sample at or after it is faulty).
    for_s : float or None
        How long it lasts; None: to the end.
    value : float
        Bias: the offset, SI (m, m/s, rad, rad/s, m/s^2); 0 otherwise.
    axis : int or None
        The component (GPS position xN/yE/h, gyro p/q/r, accel x/y/z); None: all.
    """

    sensor: str
    mode: str
    at_s: float
    for_s: float | None = None
    value: float = 0.0
    axis: int | None = None

    def active(self, t_s):
        """Whether the fault acts at time ``t_s`` (a float or a numpy array)."""
        end = math.inf if self.for_s is None else self.at_s + self.for_s
        return (t_s >= self.at_s - 1e-9) & (t_s < end - 1e-9)

    @property
    def label(self) -> str:
        """A short name, e.g. ``gps:lost`` or ``mag:bias+0.1745``."""
        what = f"bias{self.value:+.4g}" if self.mode == "bias" else self.mode
        axis = "" if self.axis is None else f"[{self.axis}]"
        return f"{self.sensor}{axis}:{what}"


def from_state_fault(fault, shown: str = "mission") -> SensorFault:
    """The real-sensor form of a sensor fault that names a state.

    Parameters
    ----------
    fault : autopilot.mission.faultfile.Fault
        A ``kind: sensor`` entry (``state``, ``mode``, ``value`` in the file's unit).
    shown : str
        The file, for the error message.

    Returns
    -------
    SensorFault

    Raises
    ------
    autopilot.core.errors.AutopilotError
        One line when the state has no sensor of its own (alpha, beta, phi, theta).
    """
    if fault.state not in STATE_SENSOR:
        allowed = ", ".join(f"{n}_{u}" for n, u in (("vt", "mps"), ("psi", "deg"),
                                                    ("h", "m"), ("p", "dps"), ("q", "dps"),
                                                    ("r", "dps"), ("xN", "m"), ("yE", "m")))
        raise AutopilotError(
            f"{shown}: faults[{fault.index}].state: {fault.state}_"
            f"{STATE_USER_UNIT[fault.state]} has no sensor of its own "
            "with real sensors (the estimator computes it); allowed: " + allowed
            + ", or name the sensor (sensor: gps|pitot|baro|mag|gyro|accel)")
    sensor, axis = STATE_SENSOR[fault.state]
    value = 0.0
    if fault.mode == "bias":
        value = float(from_user_units(fault.state, fault.value))
    return SensorFault(sensor, fault.mode, float(fault.at_s), fault.for_s, value, axis)


def parse_sensor_fault(c: Checker, raw: dict, kp: str) -> SensorFault:
    """Validate the proposed ``{kind: sensor, sensor: ..., mode: ...}`` entry.

    Parameters
    ----------
    c : autopilot.core.yamldoc.Checker
        Names the file in every message.
    raw : dict
        The entry (``at_s``, ``kind``, ``sensor``, ``mode``; optional ``axis``,
        ``value`` (bias only, the sensor's unit), ``for_s``).
    kp : str
        Its key path, e.g. ``faults[2]``.

    Returns
    -------
    SensorFault

    Raises
    ------
    autopilot.core.errors.AutopilotError
        One line naming ``<kp>.<key>`` and what is allowed.
    """
    c.mapping(raw, kp, ("at_s", "kind", "sensor", "mode"), ("axis", "value", "for_s"))
    sensor = raw["sensor"]
    if not isinstance(sensor, str) or sensor not in SENSOR_UNITS:
        c.fail(f"{kp}.sensor", f"{show(sensor) if isinstance(sensor, str) else kind(sensor)}"
               f" is not a sensor; allowed: {names(SENSOR_UNITS)}")
    mode = raw["mode"]
    if not isinstance(mode, str) or mode not in SENSOR_MODES[sensor]:
        c.fail(f"{kp}.mode", f"{show(mode) if isinstance(mode, str) else kind(mode)} is not "
               f"a mode of {sensor}; allowed: {names(SENSOR_MODES[sensor])}")
    at_s = c.number(raw["at_s"], f"{kp}.at_s", 0.0, None, "s")
    for_s = None
    if "for_s" in raw:
        for_s = c.number(raw["for_s"], f"{kp}.for_s", 0.0, 3600.0, "s", lo_open=True)
    axis = None
    axes = SENSOR_AXES.get(sensor, {})
    if "axis" in raw:
        a = raw["axis"]
        if not axes:
            c.fail(f"{kp}.axis", f"{sensor} has one reading; allowed: no axis key")
        if not isinstance(a, str) or a not in axes:
            c.fail(f"{kp}.axis", f"{show(a) if isinstance(a, str) else kind(a)} is not an "
                   f"axis of {sensor}; allowed: {names(axes)}")
        axis = axes[a]
    elif sensor in ("gyro", "accel") or (sensor == "gps" and mode == "bias"):
        c.fail(f"{kp}.axis", f"missing; {sensor} {mode} needs it: {names(axes)}")
    value = 0.0
    unit = SENSOR_UNITS[sensor]
    if mode == "bias":
        lim = BIAS_LIMITS[sensor]
        if "value" not in raw:
            c.fail(f"{kp}.value", f"missing; mode bias needs it: the offset, from "
                   f"{fmt(-lim)} to {fmt(lim)} {unit}")
        value = c.number(raw["value"], f"{kp}.value", -lim, lim, unit)
        if unit.startswith("deg"):
            value = math.radians(value)
    elif "value" in raw:
        c.fail(f"{kp}.value", f"has no meaning for mode {mode}; allowed: value only with "
               "mode bias")
    return SensorFault(sensor, mode, at_s, for_s, value, axis)


def state_index(fault: SensorFault) -> int | None:
    """The 12-state index a fault acts on when the sensors are ``ideal`` (or None).

    With ideal sensors the truth passes through, and a fault acts on the state its
    sensor measures, as the faults do today (a GPS fault on xN or yE, or on
    both when it names no axis: None then, the caller handles it).
    """
    if fault.sensor == "gps":
        return None if fault.axis is None else {0: STATE_INDEX["xN"], 1: STATE_INDEX["yE"],
                                                2: STATE_INDEX["h"]}[fault.axis]
    if fault.sensor in ("gyro",):
        return STATE_INDEX[("p", "q", "r")[fault.axis]]
    return {"pitot": STATE_INDEX["vt"], "mag": STATE_INDEX["psi"],
            "baro": STATE_INDEX["h"]}.get(fault.sensor)


__all__ = ["FAULT_MODES", "SENSOR_AXES", "SENSOR_MODES", "SENSOR_UNITS", "STATE_SENSOR",
           "SensorFault", "from_state_fault", "parse_sensor_fault", "state_index"]
